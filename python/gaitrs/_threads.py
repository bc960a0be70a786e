"""Work in background threads, so that on two cores decoding and segmentation, tracking, and
drawing and encoding the overlay run side by side (OpenCV and the tracker release the GIL for
their per-pixel work). Both also run without a thread (``threaded=False``), for a process
that shares the cores with others doing the same (``gaitrs batch``'s workers).

:func:`prefetch` runs an iterator ahead of its consumer; :class:`Sink` runs a consumer behind
its producer. Both hold at most ``depth`` items in between, so memory stays bounded, and both
hand an error in the thread on to the caller. :func:`opencv_in_one_thread` keeps OpenCV from
splitting its calls over threads of its own meanwhile.
"""

from __future__ import annotations

import contextlib
import queue
import threading
from collections.abc import Callable, Iterable, Iterator
from typing import Generic, TypeVar

__all__ = ["Sink", "opencv_in_one_thread", "prefetch"]

T = TypeVar("T")

_END = object()

_opencv = {"users": 0, "threads": 1}
"""How many :func:`opencv_in_one_thread` blocks are running, and OpenCV's thread count before
the first of them."""

_opencv_lock = threading.Lock()


@contextlib.contextmanager
def opencv_in_one_thread() -> Iterator[None]:
    """Run OpenCV's calls in the calling thread alone while the block runs (its count of
    threads put back when the last such block ends, in any thread). With decoding and
    segmentation, tracking, and writing in threads of their own on every core, OpenCV's pool
    only adds work: on the pipeline benchmark's video, 10 % of the process's CPU (2.20 against
    1.99 s, median of 10 alternating runs) for no shorter a run."""
    import cv2

    with _opencv_lock:
        if _opencv["users"] == 0:
            _opencv["threads"] = cv2.getNumThreads()
            cv2.setNumThreads(1)
        _opencv["users"] += 1
    try:
        yield
    finally:
        with _opencv_lock:
            _opencv["users"] -= 1
            if _opencv["users"] == 0:
                cv2.setNumThreads(_opencv["threads"])


def _put(out: queue.Queue, entry: tuple, stop: threading.Event) -> bool:
    """Put ``entry`` unless ``stop`` is set first; whether it was put."""
    while not stop.is_set():
        try:
            out.put(entry, timeout=0.05)
            return True
        except queue.Full:
            continue
    return False


def _produce(items: Iterable[T], out: queue.Queue, stop: threading.Event) -> None:
    """Put each item, then ``(_END, error or None)``, on ``out`` until ``stop`` is set."""
    iterator = iter(items)
    try:
        with contextlib.closing(iterator) if hasattr(iterator, "close") else contextlib.nullcontext():
            for item in iterator:
                if not _put(out, (item, None), stop):
                    return
        _put(out, (_END, None), stop)
    except BaseException as error:  # handed to the consumer, which raises it
        _put(out, (_END, error), stop)


def prefetch(items: Iterable[T], depth: int = 4, threaded: bool = True) -> Iterator[T]:
    """Yield ``items``, produced in a background thread at most ``depth`` ahead (``threaded``
    false: produced here, as each is asked for). An error in the producer is raised here;
    leaving the loop early (or an error here) stops the producer and closes ``items``."""
    if not threaded:
        iterator = iter(items)
        with contextlib.closing(iterator) if hasattr(iterator, "close") else contextlib.nullcontext():
            yield from iterator
        return
    out: queue.Queue = queue.Queue(maxsize=depth)
    stop = threading.Event()
    thread = threading.Thread(target=_produce, args=(items, out, stop), name="gaitrs-prefetch", daemon=True)
    thread.start()
    try:
        while True:
            item, error = out.get()
            if item is _END:
                if error is not None:
                    raise error
                return
            yield item
    finally:
        stop.set()
        thread.join()


class Sink(Generic[T]):
    """Calls ``consume`` on each item :meth:`put` to it, in a background thread, at most
    ``depth`` items behind (``threaded`` false: in :meth:`put` itself). Use as a context
    manager: leaving it waits for the last item (or, on an error, drops the rest) and raises an
    error ``consume`` raised."""

    def __init__(self, consume: Callable[[T], None], depth: int = 4, threaded: bool = True) -> None:
        self._consume, self._queue = consume, queue.Queue(maxsize=depth)
        self._stop, self._error = threading.Event(), None
        self._thread = threading.Thread(target=self._run, name="gaitrs-sink", daemon=True) if threaded else None
        if self._thread is not None:
            self._thread.start()

    def _run(self) -> None:
        while (item := self._queue.get()) is not _END:
            if self._error is None and not self._stop.is_set():
                try:
                    self._consume(item)
                except BaseException as error:  # raised by put() or on leaving
                    self._error = error

    def put(self, item: T) -> None:
        """Hand ``item`` to the thread; raises an error ``consume`` raised on an earlier one."""
        if self._error is not None:
            raise self._error
        if self._thread is None:
            self._consume(item)
        else:
            self._queue.put(item)

    def __enter__(self) -> Sink[T]:
        return self

    def __exit__(self, kind: type | None, *_: object) -> None:
        if self._thread is None:
            return
        if kind is not None:
            self._stop.set()
        self._queue.put(_END)
        self._thread.join()
        if kind is None and self._error is not None:
            raise self._error
