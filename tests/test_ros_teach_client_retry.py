"""RosTeachClient's retry of a call whose reply was lost, against a real Session, without a roscore:
rospy's service functions are replaced by a stand-in whose first reply is lost after the session acted
(as when the link drops or the node dies between journaling and answering)."""
from __future__ import annotations

import pytest

rospy = pytest.importorskip("rospy")
srv = pytest.importorskip("jaco_teach.srv")

from jaco_teach.study.fakes import FakeLearnerFactory  # noqa: E402
from jaco_teach.study.idempotency import RequestIds  # noqa: E402
from jaco_teach.study.interface import Group, Phase  # noqa: E402
from jaco_teach.study.journal import Journal  # noqa: E402
from jaco_teach.study.ports import KinematicArm  # noqa: E402
from jaco_teach.ros.teach_client import SERVICES, RosTeachClient  # noqa: E402
from jaco_teach.study.session import Session, SessionConfig  # noqa: E402


class LossyRospy:
    """The rospy functions RosTeachClient._call uses; ``lose`` replies are lost after the handler ran."""

    ROSException = rospy.ROSException
    ServiceException = rospy.ServiceException

    def __init__(self, session: Session, lose: int = 1, reachable: bool = True) -> None:
        self.session, self.lose, self.reachable = session, lose, reachable
        self.requests: list = []
        self.warnings: list = []

    def wait_for_service(self, name, timeout=None):
        if not self.reachable:
            raise rospy.ROSException(f"timeout exceeded while waiting for service {name}")

    def logwarn(self, text):
        self.warnings.append(text)

    def ServiceProxy(self, name, srv_type):
        def call(*args):
            req = srv_type._request_class(*args)
            self.requests.append((name, req.request_id))
            op = name.rsplit("/", 1)[-1]
            if op == "submit_feedback":
                reply = self.session.submit_feedback(req.preference, tuple(req.guidance) or (False, False),
                                                     tuple(req.correction) or (False, False),
                                                     tuple(req.save_fallback) or (False, False), req.pair_id,
                                                     request_id=req.request_id)
            else:
                reply = getattr(self.session, op)(request_id=req.request_id)
            if self.lose > 0:
                self.lose -= 1
                raise rospy.ServiceException("transport error completing service call: unable to receive data "
                                             "from sender, check sender's logs for details")
            return srv_type._response_class(ok=reply.ok, message=reply.message)
        return call


def client_over(fake: LossyRospy, attempts: int = 3) -> RosTeachClient:
    c = object.__new__(RosTeachClient)          # no Subscriber, no roscore: only the call path
    c._rospy, c.ns, c.timeout, c.attempts, c._ids = fake, "/teach", 1.0, attempts, RequestIds("test")
    c._types = {name: getattr(srv, t) for name, t in SERVICES.items()}
    return c


@pytest.fixture
def session(tmp_path):
    cfg = SessionConfig(participant="P01", group=Group(2), n_trials=3, seed=5)
    s = Session(cfg, FakeLearnerFactory(), KinematicArm(), Journal(tmp_path / "P01.jsonl"))
    yield s
    s.close()


def test_a_lost_reply_is_retried_with_the_same_id_and_counts_once(session):
    fake = LossyRospy(session, lose=0)
    c = client_over(fake)
    assert c.start_session().ok
    st = session.wait_for(lambda x: x.phase == Phase.AWAITING_FEEDBACK, 10)
    fake.lose = 1
    r = c.submit_feedback("first", pair_id=st.pair_id)
    assert r.ok and r.message == "feedback accepted"
    sent = [rid for name, rid in fake.requests if name.endswith("submit_feedback")]
    assert len(sent) == 2 and sent[0] == sent[1] == "test-2"
    assert sum(1 for e in session.journal.events if e["type"] == "feedback") == 1
    assert fake.warnings and "reply lost" in fake.warnings[0]


def test_every_call_gets_a_new_id(session):
    fake = LossyRospy(session, lose=0)
    c = client_over(fake)
    c.start_session()
    c.pause_session()
    assert [rid for _, rid in fake.requests] == ["test-1", "test-2"]


def test_replies_lost_every_time_end_in_a_refusal_that_says_so(session):
    fake = LossyRospy(session, lose=10)
    c = client_over(fake, attempts=2)
    r = c.start_session()
    assert not r.ok and "failed" in r.message and len(fake.requests) == 2
    # the session did start once: the caller may ask the state; nothing was applied twice
    assert sum(1 for e in session.journal.events if e["type"] == "session_started") == 1


def test_an_unreachable_node_is_not_retried(session):
    fake = LossyRospy(session, reachable=False)
    r = client_over(fake).start_session()
    assert not r.ok and "not reachable" in r.message and not fake.requests
