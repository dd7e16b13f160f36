"""Worker-process pools that stop at once: on Ctrl-C (or any error) the queued tasks are
cancelled and the running workers terminated, instead of waiting for them to finish."""

from __future__ import annotations

import concurrent.futures as cf


def stop_pool(pool: cf.Executor, futures=()) -> None:
    """Cancel the futures not started, shut the pool down without waiting, end its workers.

    Parameters
    ----------
    pool : concurrent.futures.Executor
        A ProcessPoolExecutor (its worker processes are terminated) or any executor (only
        cancelled and shut down).
    futures : iterable of Future
        Futures to cancel.
    """
    for future in futures:
        future.cancel()
    processes = list((getattr(pool, "_processes", None) or {}).values())
    try:
        pool.shutdown(wait=False, cancel_futures=True)
    except TypeError:  # an executor without cancel_futures (e.g. some cluster executors)
        pool.shutdown(wait=False)
    for process in processes:
        try:
            process.terminate()
        except (OSError, AttributeError):
            pass
    for process in processes:
        try:
            process.join(timeout=1.0)
        except (OSError, AttributeError, AssertionError):
            pass
