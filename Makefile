# fracpp: `make demo` sets everything up and runs the showcase; `make test` sets up and runs
# the whole suite (ctest, the installed-package consumer, pytest). Both are idempotent.
# `make sanitize` runs the C++ suite under ASan and UBSan, `make fuzz` the libFuzzer targets.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
VPY := $(VENV)/bin/python
JOBS ?= 2
CMAKE := $(VENV)/bin/cmake
CPP_BUILD := build/cpp
CPP_PREFIX := build/cpp-install
EXAMPLE_BUILD := build/example
SAN_BUILD := build/sanitize
FUZZ_SECONDS ?= 60

# ccache (installed by install-system-deps.sh, used by CMakeLists.txt when found) rewrites paths
# under this checkout to relative ones, so the Python build (build/<wheel tag>), the C++ build
# (build/cpp) and any other clone of fracpp hit one cached compile of each library source.
# ccache keys on the compiler's name too: scikit-build-core compiles with g++ (Python's sysconfig
# CXX), CMake alone would pick c++; exporting make's CXX (g++ unless set) gives both trees one.
export CCACHE_BASEDIR := $(CURDIR)
export CCACHE_NOHASHDIR := 1
export CXX

SOURCES := $(shell find cpp bindings python cmake examples -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.py' -o -name '*.pyi' -o -name 'py.typed' -o -name '*.txt' -o -name '*.in' -o -name '*.cmake' \) 2>/dev/null) CMakeLists.txt pyproject.toml
CPP_TEST_SOURCES := $(wildcard tests/cpp/*.cpp tests/cpp/CMakeLists.txt)

.PHONY: all setup demo test test-cpp test-py firmware bench sanitize fuzz clean
all: setup

$(VENV)/.system-deps: scripts/install-system-deps.sh
	bash scripts/install-system-deps.sh
	@mkdir -p $(VENV) && touch $@

$(VENV)/.tools: $(VENV)/.system-deps
	@echo "fracpp: installing the build tools (scikit-build-core, pybind11, cmake, ninja) into $(VENV)"
	test -x $(VPY) || $(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install -q --upgrade pip
	$(VPY) -m pip install -q "scikit-build-core>=0.10" "pybind11>=2.12" cmake ninja
	touch $@

# The Python package, built by scikit-build-core with warnings as errors (incremental in build/).
# The compile's progress is shown one line per source; the whole pip log is build/setup.log.
$(VENV)/.installed: $(VENV)/.tools $(SOURCES)
	@mkdir -p build
	@echo "fracpp: building the C++ library and fracpp._core (the first build compiles about 70 sources, minutes on 2 cores; later ones are incremental); log: build/setup.log"
	@set -o pipefail; FRACPP_STRICT=ON $(VPY) -m pip install -v --no-build-isolation ".[test]" 2>&1 | tee build/setup.log | \
	  sed -un -e 's#^ *\(\[[0-9]*/[0-9]*\]\) Building CXX object .*\.dir/\(.*\)\.o$$#  \1 compiling \2#p' \
	    -e 's#^ *\(\[[0-9]*/[0-9]*\]\) Linking CXX \(.*\)$$#  \1 linking \2#p' -e 's#^\(Successfully installed .*\)#  \1#p' || \
	  { tail -n 60 build/setup.log; echo "fracpp: the build failed; the whole log is build/setup.log" >&2; exit 1; }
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
# tests/py/test_peltier_hil.py runs build/firmware/peltier.elf under fracpp-peltier-hil.
test-py: setup $(CPP_BUILD)/.built build/firmware/.built
	FRACPP_CONSUMER=$(abspath $(EXAMPLE_BUILD)/fracpp_consumer) FRACPP_FIRMWARE_ELF=$(abspath build/firmware/peltier.elf) \
	  $(VPY) -m pytest -q -p no:cacheprovider

test: firmware test-cpp test-py

demo: setup
	$(VPY) -m fracpp demo --out out

# The C++ suite under AddressSanitizer and UndefinedBehaviorSanitizer (clang, findings fatal),
# in its own tree; the same tree builds the libFuzzer targets of tests/fuzz (one compile).
SAN_ENV := ASAN_OPTIONS=detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
$(VENV)/.clang: scripts/install-system-deps.sh
	bash scripts/install-system-deps.sh --clang
	@mkdir -p $(VENV) && touch $@

$(SAN_BUILD)/.configured: $(VENV)/.tools $(VENV)/.clang CMakeLists.txt cmake/fracppSanitize.cmake
	$(CMAKE) -S . -B $(SAN_BUILD) -G Ninja -DCMAKE_MAKE_PROGRAM=$(abspath $(VENV)/bin/ninja) \
	  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
	  -DFRACPP_SANITIZE=address,undefined -DFRACPP_BUILD_FUZZ=ON -DFRACPP_BUILD_TESTS=ON -DFRACPP_BUILD_PYTHON=OFF
	touch $@

sanitize: $(SAN_BUILD)/.configured
	$(CMAKE) --build $(SAN_BUILD) -j $(JOBS)
	$(SAN_ENV) $(VENV)/bin/ctest --test-dir $(SAN_BUILD) --output-on-failure -j $(JOBS)

# libFuzzer on the frame decoder and the transfer-function parser, FUZZ_SECONDS each, from a
# seed corpus of encoder-made frames written under build/ (bench/bench_fuzz.py).
FUZZ_TARGETS := peltier_decoder_fuzz fotf_parse_fuzz
$(SAN_BUILD)/.fuzzers: $(SAN_BUILD)/.configured $(SOURCES) $(wildcard tests/fuzz/*)
	$(CMAKE) --build $(SAN_BUILD) -j $(JOBS) --target $(FUZZ_TARGETS)
	touch $@

fuzz: setup $(SAN_BUILD)/.fuzzers
	$(VPY) bench/bench_fuzz.py --build $(SAN_BUILD) --seconds $(FUZZ_SECONDS)

# Benchmarks: the C++ hot paths (Google Benchmark), then the Python comparisons with peers
# (bench/bench_fuzz.py runs the fuzz targets for FUZZ_SECONDS each).
bench: setup $(CPP_BUILD)/.built $(SAN_BUILD)/.fuzzers
	$(CMAKE) -S . -B $(CPP_BUILD) -DFRACPP_BUILD_BENCH=ON > /dev/null
	$(CMAKE) --build $(CPP_BUILD) -j $(JOBS) --target fracpp_bench
	$(CPP_BUILD)/bench/cpp/fracpp_bench
	$(VPY) -m pip install -q pymittagleffler differint pycaputo "osqp>=1.0" "do-mpc>=5.0"
	FUZZ_SECONDS=$(FUZZ_SECONDS) $(VPY) bench/run_all.py

clean:
	rm -rf build out
