# fracpp: `make demo` sets everything up and runs the showcase; `make test` sets up and runs
# the whole suite (ctest, the installed-package consumer, pytest). Both are idempotent.
PYTHON ?= python3
VENV := .venv
VPY := $(VENV)/bin/python
JOBS ?= 2
CMAKE := $(VENV)/bin/cmake
CPP_BUILD := build/cpp
CPP_PREFIX := build/cpp-install
EXAMPLE_BUILD := build/example

SOURCES := $(shell find cpp bindings python cmake examples -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.py' -o -name '*.pyi' -o -name 'py.typed' -o -name '*.txt' -o -name '*.in' -o -name '*.cmake' \) 2>/dev/null) CMakeLists.txt pyproject.toml
CPP_TEST_SOURCES := $(wildcard tests/cpp/*.cpp tests/cpp/CMakeLists.txt)

.PHONY: all setup demo test test-cpp test-py firmware bench clean
all: setup

$(VENV)/.system-deps: scripts/install-system-deps.sh
	bash scripts/install-system-deps.sh
	@mkdir -p $(VENV) && touch $@

$(VENV)/.tools: $(VENV)/.system-deps
	test -x $(VPY) || $(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install -q --upgrade pip
	$(VPY) -m pip install -q "scikit-build-core>=0.10" "pybind11>=2.12" cmake ninja
	touch $@

# The Python package, built by scikit-build-core with warnings as errors (incremental in build/).
$(VENV)/.installed: $(VENV)/.tools $(SOURCES)
	FRACPP_STRICT=ON $(VPY) -m pip install -q --no-build-isolation ".[test]"
	touch $@

setup: $(VENV)/.installed

# The C++ library alone (no Python), its GoogleTest suite, an install, and an outside consumer.
$(CPP_BUILD)/.built: $(VENV)/.tools $(SOURCES) $(CPP_TEST_SOURCES)
	$(CMAKE) -S . -B $(CPP_BUILD) -G Ninja -DCMAKE_MAKE_PROGRAM=$(abspath $(VENV)/bin/ninja) \
	  -DFRACPP_STRICT=ON -DFRACPP_BUILD_TESTS=ON -DFRACPP_BUILD_PYTHON=OFF
	$(CMAKE) --build $(CPP_BUILD) -j $(JOBS)
	$(CMAKE) --install $(CPP_BUILD) --prefix $(CPP_PREFIX) > /dev/null
	$(CMAKE) -S examples/cpp -B $(EXAMPLE_BUILD) -G Ninja -DCMAKE_MAKE_PROGRAM=$(abspath $(VENV)/bin/ninja) \
	  -DCMAKE_PREFIX_PATH=$(abspath $(CPP_PREFIX))
	$(CMAKE) --build $(EXAMPLE_BUILD) -j $(JOBS)
	touch $@

test-cpp: $(CPP_BUILD)/.built
	$(VENV)/bin/ctest --test-dir $(CPP_BUILD) --output-on-failure -j $(JOBS)
	$(EXAMPLE_BUILD)/fracpp_consumer

# The Peltier board's firmware for the ATmega328P (gcc-avr), with its flash and RAM checks.
FIRMWARE_SOURCES := $(wildcard firmware/*.cpp firmware/*.hpp firmware/selftest/*.cpp) cpp/src/peltier/protocol.cpp cpp/src/peltier/device_core.cpp \
  cpp/include/fracpp/peltier/protocol.hpp cpp/include/fracpp/peltier/device_core.hpp
build/firmware/.built: $(VENV)/.system-deps scripts/build-firmware.sh $(FIRMWARE_SOURCES)
	bash scripts/build-firmware.sh
	touch $@

firmware: build/firmware/.built

# pytest exits 5 when it collected no test: that is a failure here, like any non-zero code.
# tests/py/test_consumer.py checks the output of the C++ consumer built by test-cpp.
test-py: setup $(CPP_BUILD)/.built
	FRACPP_CONSUMER=$(abspath $(EXAMPLE_BUILD)/fracpp_consumer) $(VPY) -m pytest -q -p no:cacheprovider

test: firmware test-cpp test-py

demo: setup
	$(VPY) -m fracpp demo --out out

# Benchmarks: the C++ hot paths (Google Benchmark), then the Python comparisons with peers.
bench: setup $(CPP_BUILD)/.built
	$(CMAKE) -S . -B $(CPP_BUILD) -DFRACPP_BUILD_BENCH=ON > /dev/null
	$(CMAKE) --build $(CPP_BUILD) -j $(JOBS) --target fracpp_bench
	$(CPP_BUILD)/bench/cpp/fracpp_bench
	$(VPY) -m pip install -q pymittagleffler differint pycaputo
	$(VPY) bench/run_all.py

clean:
	rm -rf build out
