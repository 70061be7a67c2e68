"""The participant display's side of tests/test_lab_netns.py: a GUI-side ROS client that makes the
participant window's calls (RosTeachClient, with its request ids and retries) and publishes the
participant window's heartbeat, run in the display's network namespace.

It drives ``--trials`` trials (feedback "first"). When trial ``--mark-trial``'s pair is being shown it
prints ``MARK <trial> <pair_id>`` and waits for a line on stdin (the test takes the link down and up
meanwhile); then it goes on. On the last trial it sends the feedback twice with one request id (a retry
after a lost reply) and checks that the two replies are the same. Prints ``DONE`` when finished, or
``FAIL <reason>`` and exits 1.
"""
from __future__ import annotations

import argparse
import sys
import time

import rospy


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=3)
    ap.add_argument("--mark-trial", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=120.0)
    a = ap.parse_args(argv)
    rospy.init_node("participant_client", disable_signals=True)   # beside the real window
    from jaco_teach import srv
    from jaco_teach.ros.lab_link import start_heartbeat
    from jaco_teach.study.interface import Phase
    from jaco_teach.ros.teach_client import RosTeachClient
    client = RosTeachClient("/teach", timeout=30.0)
    beat = start_heartbeat("/teach", "participant")

    def say(text: str) -> None:
        print(text, flush=True)

    def wait_trial(k: int):
        # PAUSED while the link was down resumes by itself once our heartbeat is heard again
        return client.wait_for(lambda s: s.phase == Phase.AWAITING_FEEDBACK and s.trial == k, a.timeout)

    try:
        client.wait_for(lambda s: s.phase == Phase.IDLE, a.timeout)
        r = client.start_session()
        if not r.ok:
            say(f"FAIL start refused: {r.message}")
            return 1
        for k in range(1, a.trials + 1):
            if k == a.mark_trial:
                # mid-trial: its pair is shown (or, on a quick machine, already awaiting the feedback)
                st = client.wait_for(lambda s: s.trial == k and s.phase in (Phase.EXECUTING_1, Phase.EXECUTING_2,
                                                                           Phase.AWAITING_FEEDBACK), a.timeout)
                say(f"MARK {k} {st.pair_id} {st.phase.value}")
                sys.stdin.readline()                   # the link goes down and comes back meanwhile
            st = wait_trial(k)
            say(f"TRIAL {k} pair {st.pair_id}")
            if k < a.trials:
                for _ in range(5):                     # a participant clicks again after a refusal
                    r = client.submit_feedback("first", pair_id=st.pair_id)
                    if r.ok:
                        break
                    say(f"refused ({r.message}); again")
                    st = wait_trial(k)
                else:
                    say(f"FAIL feedback of trial {k} refused: {r.message}")
                    return 1
            else:
                proxy = rospy.ServiceProxy("/teach/submit_feedback", srv.SubmitFeedback)
                r1 = proxy("first", [], [], [], st.pair_id, "netns-retry-1")
                r2 = proxy("first", [], [], [], st.pair_id, "netns-retry-1")
                if not (r1.ok and r2.ok and r1.message == r2.message):
                    say(f"FAIL a retried id got another reply: {r1} / {r2}")
                    return 1
        client.wait_for(lambda s: s.phase == Phase.FINISHED, a.timeout)
        say("DONE")
        return 0
    except Exception as exc:
        say(f"FAIL {type(exc).__name__}: {exc}")
        return 1
    finally:
        beat.stop()
        time.sleep(0.2)
        rospy.signal_shutdown("done")


if __name__ == "__main__":
    sys.exit(main())
