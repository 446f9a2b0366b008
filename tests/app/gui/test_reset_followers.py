""" "Reset everyone" with follow-me on: a following student is back at q = 0 on their own
arm, told they explore on their own, and keeps student mode (the arm, the numbers and the
status agree). In-process, so that the test holds the Sessions; tabs over raw websockets."""

from __future__ import annotations

import math
import weakref
from typing import Any

from tests.support.classroom_client import in_process_server, open_tab, run_in_thread

KEY = "reset-followers-key-0123456789"
WAIT = 20.0


def test_reset_everyone_puts_a_follower_at_q0_on_their_own_arm_in_student_mode(
    sessions_built: list[weakref.ref[Any]],
) -> None:
    with in_process_server(KEY) as (url, room, _viser):

        async def scenario() -> None:
            teacher_tab = await open_tab(url, "teacher")
            student_tab = await open_tab(url, "student")
            try:
                teacher, student = (r() for r in sessions_built[-2:])
                assert teacher is not None and student is not None
                assert room.login(teacher, KEY).ok
                student.set_student_mode(True)
                room.set_follow(teacher, True)
                pose = (math.radians(10), math.radians(-60), 0.12, math.radians(20))
                teacher.set_pose(pose)
                assert await student_tab.wait_until(lambda: student_tab.theta1() == 10.0, WAIT)
                assert student.on_stage  # the class's shared arm, at the instructor's pose
                assert room.reset_all(teacher) == 1
                assert await student_tab.wait_until(lambda: student_tab.theta1() == 0.0, WAIT)
                assert await student_tab.wait_until(lambda: student_tab.role() == "student", WAIT)
                assert student.state.q == (0.0, 0.0, 0.0, 0.0)
                assert not student.following and not student.on_stage  # its own arm…
                assert student.arm is not None  # …drawn at q = 0
                assert student.student_mode  # kept: the answers stay hidden
                assert teacher.state.q == pose  # the instructor's own pose is theirs
            finally:
                await student_tab.close()
                await teacher_tab.close()

        run_in_thread(scenario, 120.0, name="reset-followers")
