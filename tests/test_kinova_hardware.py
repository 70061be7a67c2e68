"""Read-only checks against a real arm, opt-in: JACO_TEACH_ARM=INTERFACE:CHANNEL (e.g. socketcan:can0).

Nothing here moves the arm: it connects, reads every joint for a second in position mode (holding
where the arm is) and checks the feedback. Skipped unless the variable is set.
"""
import os
import time

import numpy as np
import pytest

ARM = os.environ.get("JACO_TEACH_ARM", "")
pytestmark = pytest.mark.skipif(not ARM, reason="set JACO_TEACH_ARM=INTERFACE:CHANNEL to test a real arm")


def test_real_arm_answers_and_holds():
    from jaco_teach.kinova import protocol as p
    from jaco_teach.kinova.driver import Driver, Mode
    from jaco_teach.kinova.link import CanLink, open_can_bus
    from jaco_teach.robot.model import ArmModel
    from jaco_teach.kinova.settings import load_driver_config

    interface, _, channel = ARM.partition(":")
    # the lab's bus to the real arm: no fake arm, so not the simulation rig
    link = CanLink(open_can_bus(interface, channel), accept=[p.HOST], owns_bus=True)
    model = ArmModel.default()
    drv = Driver(link, model, load_driver_config())
    try:
        drv.connect()
        q0 = drv.joint_state().q
        assert np.all(np.isfinite(q0)) and model.within_limits(q0)
        drv.start()
        time.sleep(1.0)
        st = drv.status()
        assert st.mode == Mode.HOLD and st.link_ok, st.message
        assert st.missed_replies < 0.01 * 6 * st.cycles
        assert np.max(np.abs(drv.joint_state().q - q0)) < np.deg2rad(0.5)
    finally:
        drv.close()
        link.close()
