"""The teacher's panel session keeps what the person taught in the memory, and
a new session (or the robot's own tracking) starts from it."""

from __future__ import annotations

import numpy as np

from teachbot.agent.controller import TRACKING_POLICY, Controller, stored_policy
from teachbot.agent.teacher import open_teacher


def test_judged_clicks_are_kept_and_a_new_session_starts_from_them(tmp_path):
    url = f"sqlite:///{tmp_path}/m.db"
    with Controller.open(url, scene="demo") as c:
        assert c.store.load_policy(TRACKING_POLICY) is None
        session = open_teacher(c, seed=3)
        session.apply("left")
        assert c.store.load_policy(TRACKING_POLICY) is None  # not judged yet
        judged = session.apply("good")
        table, meta = c.store.load_policy(TRACKING_POLICY)
        assert np.allclose(table, judged["q"], atol=1e-4) and np.any(np.array(table) != 0)
        assert meta["taught_by"] == "teacher's panel"
        session.close()
    with Controller.open(url, scene="demo") as again:
        fresh = open_teacher(again, seed=3)
        assert np.allclose(fresh.snapshot()["q"], table, atol=1e-4)
        assert np.allclose(stored_policy(again.store, TRACKING_POLICY).q, table)
        fresh.close()
