"""The services of one episode own the threads its language-model queries run on."""

from __future__ import annotations

import threading

import pytest

from godhs_bt.services import Services
from godhs_bt.testing import Harness


def llm_threads() -> list[threading.Thread]:
    return [t for t in threading.enumerate() if t.name.startswith("godhs-llm") and t.is_alive()]


def test_the_query_threads_start_on_first_use_and_stop_with_the_services() -> None:
    before = len(llm_threads())
    services = Services()
    # A tree built offline (godhs-bt render, a spec checked at load) starts no thread.
    Harness.behaviour("SortRooms", {"target": "orange", "candidates": ["kitchen"]}).close()
    assert len(llm_threads()) == before
    pool = services.llm_pool()
    assert services.llm_pool() is pool
    assert pool.submit(lambda: threading.current_thread().name).result().startswith("godhs-llm")
    services.close()
    with pytest.raises(RuntimeError):
        pool.submit(print)
    services.close()  # safe twice
    # Asked again after closing, the services start new threads.
    again = services.llm_pool()
    assert again is not pool
    services.close()


def test_two_sessions_share_no_threads() -> None:
    first, second = Services(), Services()
    try:
        assert first.llm_pool() is not second.llm_pool()
    finally:
        first.close()
        second.close()
