"""The driver's rostest suites (real roscore, driver node with the in-process fake arm), run from pytest."""
import pytest

from rostest_support import rostest_available, run_rostest

pytestmark = pytest.mark.skipif(not rostest_available(), reason="rostest or the built package is not on the path "
                                                                "(run through ./run.sh after make build)")


@pytest.mark.parametrize("rate", [100, 333])
def test_driver_basic(rate):
    run_rostest("driver_basic.test", timeout=200, args={"rate": rate})


def test_driver_demonstration():
    run_rostest("driver_demo.test", timeout=240)


def test_driver_faults():
    run_rostest("driver_faults.test", timeout=200)
