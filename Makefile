# vibrochute front door. `make test` installs what is missing, builds, and runs every test.
SHELL := /bin/bash
PRESET ?= release
JOBS ?= $(shell nproc)
BIN := build/$(PRESET)/vibrochute

DEB_PACKAGES := cmake g++ make git pkg-config libeigen3-dev libhdf5-dev hdf5-tools libtomlplusplus-dev \
  libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox python3-h5py python3-numpy lammps

.PHONY: help deps build test test-asan clean

help:
	@echo "make deps       install the Debian packages the project needs (when missing)"
	@echo "make build      build the release preset: $(BIN)"
	@echo "make test       deps + build + the whole test suite (ctest)"
	@echo "make test-asan  unit tests under AddressSanitizer + UBSan"
	@echo "make clean      remove build/"

deps:
	@missing=$$(for p in $(DEB_PACKAGES); do dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing:" $$missing; \
	  SUDO=$$( [ $$(id -u) -eq 0 ] || echo sudo ); \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	fi

build/%/CMakeCache.txt:
	cmake --preset $*

build: deps build/$(PRESET)/CMakeCache.txt
	cmake --build --preset $(PRESET) -j $(JOBS)

test: build
	ctest --preset $(PRESET) -j $(JOBS)

test-asan: deps build/asan/CMakeCache.txt
	cmake --build --preset asan -j $(JOBS)
	ctest --preset asan -j $(JOBS)

clean:
	rm -rf build
