"""Running many simulations: any concurrent.futures.Executor, the parent the only HDF5 writer.

A ``RunSpec`` is picklable (the base configuration as TOML text, a run name, a label and the
configuration changes of that run); workers build the case, run it and return a Result of numpy
arrays. Every run's case is validated before the first one starts (bad input: nothing runs,
nothing is written). Runs already in the study file are skipped (resume); a run that fails is
recorded with status "failed" by the simulation itself, and a worker that dies (e.g. killed)
becomes a failed run with its message, so the study always goes on. A study may add runs after
its planned ones (``refine``, a speed study's peak refinement): in rounds, each validated and
stored before the next is chosen from the stored runs, so a resume goes through the same rounds.

Executors: a process pool with ``workers`` processes (default: every core), at most as many as
the study has runs and the machine has cores (make_executor says so when it caps a request), whose
workers end with the study's process (die_with_parent: a killed study leaves no orphaned worker
behind), in-process with workers = 1
(then each run shows its own progress bar over simulated time; in a process pool the runs report
their simulated-time progress through a queue to the runs bar), or a dask.distributed cluster
(``scheduler`` = its address; dask is the optional extra ``bridgetrain[dask]``): its Client's
``get_executor()`` is a concurrent.futures.Executor, so nothing else changes.
"""
from __future__ import annotations

import logging
import os
import time
from concurrent.futures import Executor, Future, ProcessPoolExecutor
from dataclasses import dataclass, field

from bridgetrain.case import Case
from bridgetrain.errors import ConfigError
from bridgetrain.output_lock import OutputLock
from bridgetrain.study_store import StudyStore

log = logging.getLogger("bridgetrain")


@dataclass(frozen=True)
class RunSpec:
    """One run of a study: its name, label (the group it belongs to: a variant, a train...) and
    configuration changes ``{"section.key": value}``."""

    name: str
    label: str
    changes: dict = field(default_factory=dict)


def execute(spec: tuple):
    """Worker entry point: (base TOML text, RunSpec, progress[, inputs]) -> Result. ``progress``:
    False, True (a bar of its own: in-process runs), or a queue receiving (name, fraction done) at
    every 2 % of simulated time (process pools: the parent shows it on the runs bar). ``inputs``:
    the base case's input files (Case.inputs: the run uses the data the study checked)."""
    from bridgetrain.simulation import run
    toml_text, run_spec, show = spec[:3]
    inputs = spec[3] if len(spec) > 3 else None
    case = Case.from_toml_text(toml_text, inputs).with_changes(run_spec.changes)
    try:
        return _execute(case, run_spec, show, run)
    finally:
        release_freed_memory()      # before the Result is pickled back: a worker's peak is the run's


def release_freed_memory() -> None:
    """Give the heap memory freed since the last call back to the system (glibc malloc_trim;
    nothing elsewhere). A run's outputs are made from many short-lived arrays below glibc's
    mmap threshold, and its Exudyn system is freed at its end: without this the freed heap stayed
    in the process (measured on R1 at 60 km/h: 545 MB resident after the run for a 222 MB Result,
    300 MB with it), and the Result's pickle (its size again) came on top."""
    import ctypes
    import sys
    if sys.platform.startswith("linux"):
        try:
            ctypes.CDLL(None).malloc_trim(0)
        except (OSError, AttributeError):
            pass


def _execute(case: Case, run_spec: RunSpec, show, run):
    if show is False:
        return run(case, name=run_spec.name)
    if show is not True:
        end, state = case.end_time(), {"last": -1.0}

        def report(t):
            fraction = min(t / end, 1.0) if end > 0 else 1.0
            if fraction - state["last"] >= 0.02:
                state["last"] = fraction
                show.put((run_spec.name, fraction))
        return run(case, name=run_spec.name, progress=report)
    from bridgetrain.progress import time_bar
    callback, close = time_bar(case.end_time(), run_spec.name)
    try:
        return run(case, name=run_spec.name, progress=callback)
    finally:
        close()


StudyLock = OutputLock     # one writer per study file (bridgetrain.output_lock), as for every results file


def die_with_parent(parent: int | None = None) -> None:
    """A worker process (or the progress manager) of a study ends when the study's process
    does, however it ends (issue 30 family 1: killed alone, the main process left its workers
    idle for ever): on Linux the kernel sends it SIGKILL when its parent ends (prctl
    PR_SET_PDEATHSIG), and everywhere a thread checks once a second that its parent is still
    the process that started it (``parent``, its PID; None: the parent at start)."""
    import signal
    import sys
    import threading

    if sys.platform.startswith("linux"):
        try:
            import ctypes
            ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGKILL), 0, 0, 0)   # 1: PR_SET_PDEATHSIG
        except (OSError, AttributeError):
            pass
    expected = os.getppid() if parent is None else parent
    if os.getppid() != expected:        # the parent ended before the line above
        os._exit(1)

    def watch():
        while True:
            time.sleep(1.0)
            if os.getppid() != expected:
                os._exit(1)
    threading.Thread(target=watch, name="bridgetrain-parent-watch", daemon=True).start()


def _init_worker(parent: int | None) -> None:
    """Process-pool initializer: Ctrl-C is the parent's (interrupt.ignore_in_workers), and the
    worker ends with its parent (die_with_parent)."""
    from bridgetrain.interrupt import ignore_in_workers
    ignore_in_workers()
    die_with_parent(parent)


def _direct_parent() -> int | None:
    """This process's PID if pool workers are its direct children (start methods fork, spawn),
    else None (forkserver: their parent is the server)."""
    import multiprocessing
    return os.getpid() if multiprocessing.get_start_method() in ("fork", "spawn") else None


def cores() -> int:
    """The cores this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def worker_count(workers: int | None, runs: int | None = None) -> int:
    """The worker processes of a pool: ``workers`` (None: every core), at most the cores and
    ``runs`` (the runs to make; None: no bound), at least 1; a request it caps is logged (issue
    30 family 1: --workers 1000 forked 1000 processes for 6 runs)."""
    n = cores() if workers is None else workers
    limits = [(cores(), f"{cores()} core(s) on this machine")]
    if runs is not None:
        limits.append((max(1, runs), f"{runs} run(s) to make"))
    bound, why = min(limits, key=lambda lw: lw[0])
    if n > bound:
        if workers is not None:
            log.info("--workers %d: %d worker process(es) are used (%s)", workers, bound, why)
        n = bound
    return max(1, n)


class InlineExecutor(Executor):
    """Runs each submitted call at once in this process (workers = 1). ``run_study`` does not
    submit to it: it runs its specs one by one, each stored before the next starts."""

    def submit(self, fn, *args, **kwargs):
        """Call ``fn(*args, **kwargs)`` now; a finished Future with its result or exception."""
        fut = Future()
        try:
            fut.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # noqa: BLE001 - handed to the caller through the future
            fut.set_exception(exc)
        return fut


def make_executor(workers: int | None, scheduler: str | None, runs: int | None = None):
    """(executor, close) for a worker count or a dask scheduler address; close() releases it.
    A process pool has worker_count(workers, runs) processes."""
    if scheduler:
        try:
            from dask.distributed import Client
        except ImportError:
            raise ConfigError("--scheduler", scheduler, "an address usable with dask.distributed "
                              "(install the extra: pip install 'bridgetrain[dask]')") from None
        client = Client(scheduler)
        executor = client.get_executor()

        def close():
            executor.shutdown(wait=False)
            client.close()
        return executor, close
    if workers is not None and workers < 1:
        raise ConfigError("--workers", workers, "an integer >= 1")
    n = worker_count(workers, runs)
    executor = InlineExecutor() if n == 1 else ProcessPoolExecutor(max_workers=n, initializer=_init_worker,
                                                                   initargs=(_direct_parent(),))
    return executor, lambda: executor.shutdown(cancel_futures=True)


MAX_ROUNDS = 64     # refinement rounds at most (a study's own caps end it long before)


def run_study(study: str, parameters: dict, base: Case, specs: list[RunSpec], path, executor: Executor | None = None,
              workers: int | None = None, scheduler: str | None = None, progress: bool = True, post=None,
              histories: str = "all", governing_metric: str = "max_acceleration_en1990", refine=None) -> dict:
    """Run every spec not yet in the study file ``path``; returns {name: Result} of the runs done
    now, each with its status, message, summary and statistics but not its time histories (they
    are in the file, as are its input files: a study's memory does not grow with its runs). ``histories`` "governing":
    the file keeps the time histories of the governing runs only (StudyStore).

    ``refine``: None, or ``refine(summary) -> [RunSpec]`` (a study's refinement hook, e.g. the
    peak refinement of a speed study): once the planned runs are done it is called with the
    summary of every run so far (StudyStore.summary) and its new runs (names not yet in the
    study) are validated, run and stored, round after round, until a round brings none (or
    MAX_ROUNDS). Each round is stored before the next is asked for; the hook decides from the
    stored runs alone, so a study stopped or killed in its refinement resumes through the same
    rounds (the runs already there are skipped) and ends with the same runs. The file is made
    complete (with /study/) only when the refinement has ended."""
    names = [s.name for s in specs]
    if len(set(names)) != len(names):
        raise ValueError("run names must be unique")
    # validate every run before the first starts; its resolved configuration as the worker makes it
    planned = _planned(base, specs)
    from bridgetrain import interrupt
    from bridgetrain.inputs import using_case

    with OutputLock(path, f"study {study!r}"), interrupt.deferred(finish_run_in_flight=True), using_case(base):
        results = _run_locked(study, parameters, base, specs, path, planned, executor, workers, scheduler, progress, post,
                              histories, governing_metric, refine)
        if interrupt.stop_after_run():
            if _is_complete(path):      # every run had started before Ctrl-C: say so, not "resume"
                log.warning("%s: interrupted, but every run had already started and finished: %s is complete",
                            study, path)
                return results
            raise KeyboardInterrupt   # the finished runs are stored: the CLI says how to resume
        return results


def _is_complete(path) -> bool:
    import h5py
    try:
        with h5py.File(path, "r") as f:
            return bool(f.attrs.get("complete", False))
    except OSError:
        return False


def _planned(base: Case, specs) -> dict:
    """{run name: its resolved configuration (TOML)} (ConfigError for a bad run: nothing runs)."""
    base_text = base.toml
    return {s.name: Case.from_toml_text(base_text, base.inputs).with_changes(s.changes).toml for s in specs}


def _run_locked(study, parameters, base, specs, path, planned, executor, workers, scheduler, progress, post,
                histories="all", governing_metric="max_acceleration_en1990", refine=None) -> dict:
    from bridgetrain import interrupt

    names = [s.name for s in specs]
    store = StudyStore(path, study, parameters, base.toml, names, {s.name: s.label for s in specs}, planned,
                       histories, governing_metric, inputs=base.inputs)
    complete = store.check()
    store.start()
    done = store.finished()
    todo = [s for s in specs if s.name not in done]
    if done:
        log.info("%s: %d of %d runs already in %s, %d to run", study, len(done), len(specs), path, len(todo))
    close = None
    if executor is None:    # a refining study sizes its pool by its planned runs (its rounds come later)
        executor, close = make_executor(workers, scheduler, len(todo) if refine is None or complete else len(specs))
    inline = isinstance(executor, InlineExecutor)
    bar = _progress_bar(len(specs), len(specs) - len(todo), progress, study)
    watcher = _RunWatcher(bar) if progress and isinstance(executor, ProcessPoolExecutor) else None
    results: dict = {}
    every = list(specs)
    refined = refine is None or complete      # no refinement, or a complete file holds it
    try:
        show = True if (progress and inline) else (watcher.queue if watcher else False)
        run = _Batch(base, store, executor, inline, show, results, bar, watcher)
        run(todo)
        rounds = 0
        while not refined and not interrupt.stop_after_run():
            if rounds >= MAX_ROUNDS:
                log.warning("%s: refinement stopped after %d rounds", study, rounds)
                refined = True
                break
            rounds += 1
            new = [s for s in dict((s.name, s) for s in refine(store.summary())).values() if s.name not in store]
            if not new:
                refined = True
                break
            store.extend([s.name for s in new], {s.name: s.label for s in new}, _planned(base, new))
            every += new
            done = store.finished([s.name for s in new])
            todo = [s for s in new if s.name not in done]
            log.info("%s: refinement round %d, %d runs (%d already in %s)", study, rounds, len(new), len(done), path)
            bar.grow(len(new), len(done))
            run(todo)
        # --histories governing after a kill: the governing runs of the earlier session lost their
        # held histories; run them again (in this process: a few runs) to store them
        missing = set() if interrupt.stop_after_run() else set(store.missing_histories())
        for s in (s for s in every if s.name in missing):
            res, exc = _outcome(lambda s=s: execute(_work(base, s, False)))
            if exc is None and res.ok:
                store.add_histories(res)
            else:
                log.warning("run %s: its time histories could not be made again: %s", s.name, exc or res.message)
    finally:
        if watcher:
            watcher.stop()
        bar.close()
        store.finish(post, complete=refined)
        if close is not None:
            close()
    return results


class _Batch:
    """Runs a list of specs on the study's executor, storing each as it finishes (the parent the
    only writer); in-process (InlineExecutor) one at a time, each on disk before the next starts.
    Ctrl-C: no new run starts (a pool's runs in flight finish)."""

    def __init__(self, base, store, executor, inline, show, results, bar, watcher):
        self.base, self.store, self.executor, self.inline, self.show = base, store, executor, inline, show
        self.results, self.bar, self.watcher = results, bar, watcher

    def __call__(self, todo) -> None:
        from dataclasses import replace

        from bridgetrain import interrupt

        base, show = self.base, self.show
        if not todo or interrupt.stop_after_run():
            return
        if self.inline:   # one run at a time, each on disk before the next starts; Ctrl-C: none after
            finished = ((s, _outcome(lambda s=s: execute(_work(base, s, show))))
                        for s in todo if not interrupt.stop_after_run())
        else:
            finished = self._pool(todo)
        for s, (res, exc) in finished:
            if exc is not None:  # a worker died or raised outside the simulation
                res = _failed(base, s, exc)
            self.store.add(res)
            done = self.results[res.name] = replace(res, datasets={}, inputs={})    # both are in the file
            del res         # the histories are on disk: nothing of them is held
            release_freed_memory()
            if done.status != "ok":
                log.warning("run %s failed: %s", done.name, done.message)
            if self.watcher:
                self.watcher.done(done.name)
            self.bar.update(1)

    def _pool(self, todo):
        """(spec, outcome) of the runs as they finish, with at most as many runs submitted as the
        executor has workers (executor_slots; a process pool queues what it is given and runs it
        even after Ctrl-C: submitted work cannot be taken back), so after Ctrl-C the runs in
        flight finish and no new one starts. The workers a finished batch frees get their next
        runs before the batch is handed on to be stored (issue 29: a worker waited idle while the
        parent wrote the run it had just returned)."""
        from concurrent.futures import FIRST_COMPLETED, wait

        from bridgetrain import interrupt

        slots = executor_slots(self.executor, len(todo))
        waiting, running = list(todo), {}

        def fill():
            while waiting and len(running) < slots and not interrupt.stop_after_run():
                s = waiting.pop(0)
                running[self.executor.submit(execute, _work(self.base, s, self.show))] = s
        fill()
        while running:
            finished = [(running.pop(fut), fut) for fut in wait(running, return_when=FIRST_COMPLETED)[0]]
            fill()
            while finished:
                yield _take(finished)       # held here no longer: the caller frees it once stored


def _take(finished: list) -> tuple:
    """(spec, outcome) of the first of ``finished`` [(spec, future)], removed from it."""
    s, fut = finished.pop(0)
    return s, _outcome(fut.result)


def executor_slots(executor: Executor, runs: int) -> int:
    """How many runs to have submitted at once: a process pool's workers, a dask cluster's
    worker threads (its Client's ``nthreads``; ``runs`` while it has none yet), else ``runs``."""
    n = int(getattr(executor, "_max_workers", 0) or 0)
    client = getattr(executor, "_client", None)
    if not n and client is not None:
        try:
            n = sum(client.nthreads().values())
        except Exception:  # noqa: BLE001 - a cluster that cannot say: every run at once
            n = 0
    return max(1, n or runs)


def _work(base: Case, spec: RunSpec, show) -> tuple:
    """The argument of ``execute``: (base TOML, spec, progress), and the base case's input files
    when it has any."""
    return (base.toml, spec, show) + ((base.inputs,) if base.inputs else ())


def _outcome(call):
    """(result, None) or (None, exception) of ``call()``; KeyboardInterrupt passes through."""
    try:
        return call(), None
    except Exception as exc:  # noqa: BLE001 - recorded as a failed run
        return None, exc


def _failed(base: Case, spec: RunSpec, exc: Exception):
    from bridgetrain.result import Result
    case = base.with_changes(spec.changes)
    r = Result(spec.name, case.toml, case.speed, status="failed",
               message=f"worker error: {type(exc).__name__}: {exc} (at {time.strftime('%Y-%m-%d %H:%M:%S')})",
               inputs=dict(case.inputs), solver_settings=case.solver.datasets())
    return r


class _RunWatcher:
    """Shows the simulated-time progress of the runs in the workers on the runs bar's postfix."""

    def __init__(self, bar):
        import threading
        from multiprocessing.managers import SyncManager
        self.manager = SyncManager()        # its server process ends with this one (die_with_parent)
        self.manager.start(die_with_parent, (os.getpid(),))
        self.queue = self.manager.Queue()
        self.bar, self.active, self.running = bar, {}, True
        self.thread = threading.Thread(target=self._loop, daemon=True)
        self.thread.start()

    def _loop(self):
        import queue as _queue
        while self.running:
            try:
                name, fraction = self.queue.get(timeout=0.2)
            except (_queue.Empty, EOFError, OSError):
                continue
            self.active[name] = fraction
            self._show()

    def _show(self):
        self.bar.set_postfix_str(", ".join(f"{n} {100 * f:.0f}%" for n, f in sorted(self.active.items())))

    def done(self, name):
        self.active.pop(name, None)
        self._show()

    def stop(self):
        self.running = False
        self.thread.join(timeout=1.0)
        self.manager.shutdown()


class _NoBar:
    def set_postfix_str(self, text):
        pass

    def grow(self, total, done):
        pass

    def update(self, n):
        pass

    def close(self):
        pass


def _progress_bar(total: int, initial: int, enabled: bool, desc: str):
    if not enabled:
        return _NoBar()
    from tqdm import tqdm

    class _Bar(tqdm):
        def grow(self, total, done):
            """``total`` more runs, ``done`` of them already in the file (a refinement round)."""
            self.total += total
            self.update(done)
    return _Bar(total=total, initial=initial, unit="run", desc=desc)
