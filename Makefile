# One set-up path for newcomers and CI. Everything lands in ignored folders of the checkout:
#   .venv/       venv made from Debian's /usr/bin/python3 with system site packages
#   .build/ws/   catkin workspace whose src/jaco_teach points at this checkout
# `make setup` is idempotent and quick when nothing changed.

SHELL      := /bin/bash
ROOT       := $(CURDIR)
VENV       := $(ROOT)/.venv
WS         := $(ROOT)/.build/ws
PY         := $(VENV)/bin/python
SYSPY      := /usr/bin/python3
# Debian's tools first: the pyenv python3 on PATH cannot see Debian's dist-packages.
export PATH := /usr/bin:/bin:$(PATH)
PYTEST_ARGS ?=

DEMO_ARGS ?=
# With a display, `make demo` opens the participant window and the experimenter panel on the sim stack
# (a person takes part); without one (or with GUI=0) a simulated participant plays headless.
GUI ?= $(if $(DISPLAY)$(WAYLAND_DISPLAY),1,0)

.PHONY: setup apt venv build test bench demo clean help

help:
	@echo "make demo    run a whole simulated 40-trial session on the fake arm (sets up first)"
	@echo "make test    set up, build, run every test (unit, extension, rostest suites)"
	@echo "make bench   set up, build, run the benchmarks (installs the measured peers into .venv)"
	@echo "make setup   apt packages, venv, catkin build"

setup: apt venv build

apt:
	@tools/setup_apt.sh

$(VENV)/.stamp: requirements.txt
	@test -x $(PY) || $(SYSPY) -m venv --system-site-packages $(VENV)
	@$(PY) -m pip install -q --disable-pip-version-check -r requirements.txt
	@touch $@

venv: $(VENV)/.stamp

$(WS)/src/jaco_teach:
	@mkdir -p $(WS)/src
	@ln -sfn $(ROOT) $(WS)/src/jaco_teach

build: venv $(WS)/src/jaco_teach
	@mkdir -p $(ROOT)/.build
	@# flock: several shells may build at once; catkin's build folder takes one at a time.
	@source $(VENV)/bin/activate && flock $(ROOT)/.build/build.lock \
	  catkin_make -C $(WS) -DPYTHON_EXECUTABLE=$(PY) -DCMAKE_BUILD_TYPE=Release \
	    -DCATKIN_ENABLE_TESTING=OFF -j2 > $(ROOT)/.build/catkin_make.log 2>&1 \
	  || { tail -n 60 $(ROOT)/.build/catkin_make.log; echo "catkin_make failed: full log in .build/catkin_make.log"; exit 1; }
	@echo "build: ok (log in .build/catkin_make.log)"

test: setup
	@./run.sh python -m pytest tests $(PYTEST_ARGS)

$(VENV)/.bench-stamp: requirements-bench.txt $(VENV)/.stamp
	@$(PY) -m pip install -q --disable-pip-version-check -r requirements-bench.txt
	@touch $@

bench: setup $(VENV)/.bench-stamp
	@./run.sh python bench/run_all.py --json .build/bench.json

demo: setup
ifeq ($(GUI),1)
	@./run.sh scripts/demo --gui $(DEMO_ARGS)
else
	@./run.sh scripts/demo $(DEMO_ARGS)
endif

clean:
	rm -rf $(ROOT)/.build
