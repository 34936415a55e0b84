# SPDX-License-Identifier: Apache-2.0
"""The wire from Python: iterate over a reader's samples, raise a task event as `duet task event` does."""
import time

from . import _duet


def samples(reader, timeout_s=1.0):
    """Yields the reader's samples as they arrive; returns after `timeout_s` without one."""
    while True:
        s = reader.take()
        if s is not None:
            yield s
            continue
        if not reader.wait(timeout_s):
            return


def wait_matched(endpoint, timeout_s=10.0):
    """Waits until a writer has a reader (or a reader a writer); False after `timeout_s`."""
    end = time.monotonic() + timeout_s
    count = (lambda: endpoint.matched_readers) if hasattr(endpoint, "matched_readers") else (lambda: endpoint.matched_writers)
    while count() < 1:
        if time.monotonic() > end:
            return False
        time.sleep(0.01)
    return True


def task_event(participant, robot, name, planner="planner", timeout_s=10.0):
    """Raises task event `name` for the planner `planner` of `robot` (its file's robot_name), once a planner reads
    the event topic; raises TimeoutError when none does within `timeout_s`."""
    topic = _duet.topic(robot, planner, "event")
    w = participant.writer(topic, "TaskEvent")
    if not wait_matched(w, timeout_s):
        raise TimeoutError(f"no planner reads {topic} within {timeout_s} s (is the task running, on this domain and vendor?)")
    if not w.publish({"header": {"stamp_ns": time.time_ns(), "seq": 1}, "name": name}):
        raise RuntimeError(f"publishing on {topic} failed")
    return w
