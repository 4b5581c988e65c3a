# vibrochute front door. `make test` installs what is missing, builds, and runs every test.
SHELL := /bin/bash
PRESET ?= release
JOBS ?= $(shell nproc)
BIN := build/$(PRESET)/vibrochute

# ParaView (about 1 GB installed) is the reader the frames' XDMF test opens them with (Debian's VTK,
# python3-vtk9, has no XDMF reader); xvfb draws with it without a display (figures/paraview_still.py).
# NO_PARAVIEW=1 (make deps / make test) leaves them out; that test then skips, saying so. Without the
# opt-out a missing ParaView fails the test.
PARAVIEW_PACKAGES := paraview python3-paraview xvfb xauth
DEB_PACKAGES := cmake g++ make git pkg-config libeigen3-dev libhdf5-dev hdf5-tools libtomlplusplus-dev \
  libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox python3-h5py python3-numpy lammps openmpi-bin liggghts \
  slurm-wlm munge ffmpeg python3-ase shellcheck clang-format $(if $(NO_PARAVIEW),,$(PARAVIEW_PACKAGES))
export VIBROCHUTE_NO_PARAVIEW := $(NO_PARAVIEW)

FIDELITY ?= quick
# Every figure manifest is a figure (a new figure: its manifest and its gnuplot script, README Architecture).
FIGS := $(sort $(patsubst campaigns/%.toml,%,$(wildcard campaigns/fig-*.toml)))
# Studies beyond the paper's figures (not part of `make figures`): the accuracy-cost study.
STUDIES := fig-cost flow-range
# A figure's manifest: campaigns/<figure>.toml, except the studies'.
manifest = campaigns/$(if $(filter fig-cost,$(1)),accuracy-cost,$(1)).toml
CASE_JOBS ?= $(JOBS)
# Chains of vibrated cases (README, Campaigns): CHAIN=fixed|loose|off and CHAIN_SPLIT=N override the
# tier's and the manifest's `chain`.
CHAIN ?=
CHAIN_SPLIT ?=
# A part of a figure too long for one sitting (README, Results): WHERE="gravity.angle=23" runs, reduces
# and plots only the cases with those scene values; `make publish ... WHERE=...` merges the part's rows
# into the published figure.
WHERE ?=
PLAN_ARGS := $(if $(CHAIN),--chain $(CHAIN)) $(if $(CHAIN_SPLIT),--chain-split $(CHAIN_SPLIT)) \
  $(foreach w,$(WHERE),--where $(w))

# The figures whose tables `make claims` reads, and the flow-range cases (campaigns/flow-range.toml).
CLAIM_FIGS := fig-2 fig-4 fig-5 fig-6 fig-7 fig-8 fig-A1 fig-A2 flow-range

.PHONY: help deps build test peer-count test-asan test-long clean format figures status references bench claims movie approach-validation publish results $(FIGS) $(STUDIES)

help:
	@echo "make deps       install the Debian packages the project needs (when missing)"
	@echo "make build      build the release preset: $(BIN)"
	@echo "make test       deps + build + the whole test suite (ctest), then the unit tests under ASan + UBSan"
	@echo "make test-asan  unit tests under AddressSanitizer + UBSan"
	@echo "make test-long  the opt-in long tests (label long): 1e6-step energy drift, hard cases for 500 cycles"
	@echo "make figures    every figure of the paper at FIDELITY=$(FIDELITY) (smoke | quick | paper)"
	@echo "make fig-N      one figure: figures/out/fig-N.png (fig-1 ... fig-8, fig-A1, fig-A2); WHERE=\"gravity.angle=23\": one part"
	@echo "make claims     the paper's claims against our numbers at FIDELITY: figures/out/claims.md (runs what is missing)"
	@echo "make approach-validation FIDELITY=paper   coarse dt and warm starts against cold runs: figures/out/approach-validation.md"
	@echo "make results    every figure and claims.md redrawn from the published results/paper/ (seconds, no simulation)"
	@echo "make publish    copy FIDELITY's figures and tables into results/FIDELITY/ (PUBLISH=\"fig-4 fig-5\": those only), claims.md, PROVENANCE.toml"
	@echo "make fig-cost   what accuracy costs in time: error against wall time per knob (campaigns/accuracy-cost.toml)"
	@echo "make movie      CASE=vibrated|ballistic|fixed (campaigns/movie.toml): figures/out/movie-CASE.mp4 and its phase snapshots"
	@echo "make format     clang-format every C++ source in place (make test checks it: house.clang_format)"
	@echo "make bench      speed against LAMMPS (ratio, breakdown, roofline, memory), then the cost of each effect"
	@echo "make validate   the long LAMMPS flow comparisons at the paper's dt (tests/lammps/README.md)"
	@echo "make references regenerate the CI reference curves (figures/reference/)"
	@echo "make status     cases done / running / failed / missing per figure, and the time left"
	@echo "make clean      remove build/ (runs/ and figures/ keep their results)"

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

# The whole suite: every test of the release build, then the unit tests under ASan + UBSan; last, how
# many peer checks ran against a real lmp / liggghts (tests/lammps/: each one that found its peer
# leaves a file in $(PEER_CHECKS); without a peer they fail, unless VIBROCHUTE_PEERS=off).
PEER_CHECKS := build/$(PRESET)/tests/lammps/work/peer_checks
test: build
	@rm -rf $(PEER_CHECKS)
	ctest --preset $(PRESET) -j $(JOBS) || { $(MAKE) --no-print-directory peer-count; exit 1; }
	$(MAKE) --no-print-directory test-asan
	@$(MAKE) --no-print-directory peer-count

peer-count:
	@n=$$(ls $(PEER_CHECKS) 2>/dev/null | wc -l); \
	lmp=$$(ls $(PEER_CHECKS) 2>/dev/null | grep -c '\.lmp$$'); ligg=$$(ls $(PEER_CHECKS) 2>/dev/null | grep -c '\.liggghts$$'); \
	echo "[peers] $$n peer checks ran: $$lmp against LAMMPS (lmp), $$ligg against LIGGGHTS (liggghts)$$( \
	  [ "$$VIBROCHUTE_PEERS" = off ] && echo '; VIBROCHUTE_PEERS=off: every other peer check was skipped')"

# Opt-in (not part of `make test`): tests/long/, a few minutes.
test-long: build
	ctest --preset long

test-asan: deps build/asan/CMakeCache.txt
	cmake --build --preset asan -j $(JOBS)
	ctest --preset asan -j $(JOBS)

clean:
	rm -rf build

# C++ layout (.clang-format, Debian's clang-format 14): `make format` rewrites the sources in place;
# `make test` fails on a file it would change (house.clang_format).
format:
	@find engine tests \( -name '*.cpp' -o -name '*.hpp' \) -print0 | xargs -0 clang-format -i

# Figures: plan each figure's cases (case files + a Makefile fragment), then one make runs every
# missing case ($(CASE_JOBS) at a time), reduces and plots. Runs shared by figures run once.
define plan_figures
	@mkdir -p build/plan
	@$(foreach f,$(1),$(BIN) campaign plan $(call manifest,$(f)) --tier $(FIDELITY) $(PLAN_ARGS) --makefile build/plan/$(f).$(FIDELITY).mk &&) true
	@start=$$(date +%s); \
	$(MAKE) --no-print-directory -j $(CASE_JOBS) -f campaigns/campaign.mk FIGS="$(1)" FIDELITY=$(FIDELITY) VIBROCHUTE=$(abspath $(BIN)) \
	  PLAN_ARGS="$(PLAN_ARGS)" \
	  && wall=$$(( $$(date +%s) - start )) && echo "[figures] $(1) at $(FIDELITY) fidelity: $$wall s" \
	  && mkdir -p runs/$(FIDELITY) && echo "$$(date -u +%FT%TZ) $$wall s on $$(nproc) cores: $(1)$(if $(WHERE), where $(WHERE))" >> runs/$(FIDELITY)/campaign-times.log
endef

figures: build
	$(call plan_figures,$(FIGS))

$(FIGS) $(STUDIES): build
	$(call plan_figures,$@)

# Every claim of the paper, evaluated from the figures' tables at this tier (figures/claims.py).
claims: build
	$(call plan_figures,$(CLAIM_FIGS))
	@/usr/bin/python3 figures/claims.py figures/data/$(FIDELITY) --out figures/out/claims.md

# Cheap transients against cold runs at the paper's dt (issue 16): the coarse-dt approach
# (campaigns/approach-validation.toml: 8 cases cold and coarse) and warm starts (warm-validation*.toml),
# then figures/out/approach-validation.md. Meaningful at FIDELITY=paper (other tiers cut the transient).
VALIDATIONS := approach-validation warm-validation warm-validation-neighbour
approach-validation: build
	@mkdir -p build/plan
	@$(foreach m,$(VALIDATIONS),$(BIN) campaign plan campaigns/$(m).toml --tier $(FIDELITY) --makefile build/plan/$(m).$(FIDELITY).mk &&) true
	@$(MAKE) --no-print-directory -j $(CASE_JOBS) -f campaigns/campaign.mk FIGS="$(VALIDATIONS)" FIDELITY=$(FIDELITY) \
	  VIBROCHUTE=$(abspath $(BIN)) $(foreach m,$(VALIDATIONS),figures/data/$(FIDELITY)/$(m)/cases.dat)
	@/usr/bin/python3 figures/continuation_validation.py figures/data/$(FIDELITY) runs/$(FIDELITY) \
	  --out figures/out/approach-validation.md

# Published results (README, Results): `make publish FIDELITY=paper` copies each figure's tables, PNG
# and PDF into results/<tier>/ (PUBLISH: every figure and flow-range, or those named, e.g.
# PUBLISH="fig-4 fig-5": figures already published stay), evaluates claims.md from what is there and writes
# PROVENANCE.toml (refused unless each named figure is complete and of the engine's physics version);
# `make results` redraws every published figure and claims.md into figures/out/ in seconds, simulating nothing.
RESULTS ?= results/paper
PUBLISH ?= $(FIGS) flow-range
publish: build
	@/usr/bin/python3 figures/publish.py $(BIN) $(FIDELITY) $(PUBLISH) $(if $(WHERE),--merge "$(WHERE)")

results:
	@figures/draw_results.sh $(RESULTS) figures/out

# A movie of one case of campaigns/movie.toml (CASE = its series): the case runs with frames (once,
# cached like any case), then figures/movie.sh draws it: figures/out/movie-CASE.mp4 (and -phases.png).
CASE ?= vibrated
movie: build
	@mkdir -p build/plan
	@$(BIN) campaign plan campaigns/movie.toml --tier $(FIDELITY) --makefile build/plan/movie.$(FIDELITY).mk
	@$(MAKE) --no-print-directory -f campaigns/campaign.mk FIGS=movie FIDELITY=$(FIDELITY) VIBROCHUTE=$(abspath $(BIN)) \
	  figures/out/$(FIDELITY)/movie-$(CASE).mp4
	@for f in figures/out/$(FIDELITY)/movie-$(CASE)*; do cp -f $$f figures/out/; echo "[movie] figures/out/$${f##*/}"; done

# The engine against LAMMPS on the identical state (alternating, 1 thread each), its breakdown, the
# roofline estimate and memory; then the Google Benchmark cases of each effect's cost (engine/bench/).
# States are prepared once and cached under build/bench/.
bench: build
	build/$(PRESET)/vibrochute_peer_bench
	build/$(PRESET)/vibrochute_bench

# Regenerates the stored CI reference curves (figures/reference/regression/); commit the result.
references: build
	tests/regression/run_regression.sh $(abspath $(BIN)) $(CURDIR) $(CURDIR)/build/references store

status: build
	@$(BIN) campaign status $(foreach f,$(FIGS) $(STUDIES),$(call manifest,$(f))) --tier $(FIDELITY) $(PLAN_ARGS)

# LAMMPS validation (tests/lammps/README.md): the steady-flow comparison with a real `lmp` at the
# paper's dt = 5e-5, fixed and vibrated base, and the strongly vibrated base (A = 0.3 d, f = 3 f_g) by
# ensembles of realisations; prints the tables (quantity, vibrochute, LAMMPS, error, verdict). Opt-in,
# about 30 minutes on two cores. `make test` runs the short ones.
.PHONY: validate
validate: build
	build/$(PRESET)/tests/lammps/lammps_validate
