# Runs, reduces and plots figures. Called by the top Makefile (`make fig-N`, `make figures`) after
# `vibrochute campaign plan` has written each figure's fragment: FIGS, FIDELITY and VIBROCHUTE are set,
# and PLAN_ARGS when the plan was made with --chain/--chain-split/--where. A chain link's run file depends on
# its predecessor's (the fragment says so): a failed link stops only the links after it.
# A case's result runs/<tier>/<id>/run.h5 appears only when the run is complete (written as .partial,
# renamed), so an interrupted campaign reruns only what is missing.
.DEFAULT_GOAL := all
.SECONDARY:
PLAN := build/plan
DATA := figures/data/$(FIDELITY)
OUT := figures/out
include $(foreach f,$(FIGS),$(PLAN)/$(f).$(FIDELITY).mk)

.PHONY: all
all: $(foreach f,$(FIGS),$(OUT)/$(FIDELITY)/$(f).png)
	@for f in $(FIGS); do cp -f $(OUT)/$(FIDELITY)/$$f.png $(OUT)/$$f.png; cp -f $(OUT)/$(FIDELITY)/$$f.pdf $(OUT)/$$f.pdf; \
	  echo "[figure] $(OUT)/$$f.png ($(FIDELITY))"; done

runs/%/run.h5: runs/%/case.toml
	@$(VIBROCHUTE) campaign run-case $(@D)

runs/bases/%.h5: runs/bases/%.toml
	@echo "[base] pouring $@"
	@$(VIBROCHUTE) base $< --set run.progress=off --out $@

.SECONDEXPANSION:
# The plan fragment is a prerequisite too: it is rewritten only when the plan changes (e.g. another WHERE).
$(DATA)/%/cases.dat: $$($$*_$(FIDELITY)_RUNS) $$($$*_MANIFEST) $(PLAN)/%.$(FIDELITY).mk
	@$(VIBROCHUTE) campaign data $($*_MANIFEST) --tier $(FIDELITY) $(PLAN_ARGS) --to $(@D)

$(OUT)/$(FIDELITY)/%.png: $(DATA)/%/cases.dat figures/%.gp figures/style.gp
	@mkdir -p $(@D)
	@gnuplot -e "data='$(DATA)/$*'; out='$(OUT)/$(FIDELITY)/$*'" figures/$*.gp

# Movies (`make movie CASE=<series>`): the run of a series of campaigns/movie.toml, its frames drawn
# by figures/movie.sh (gnuplot frames joined by ffmpeg) into an MP4 and the four phase snapshots.
$(OUT)/$(FIDELITY)/movie-%.mp4: $$(movie_$(FIDELITY)_$$*_RUNS) figures/movie.sh figures/movie.gp figures/phases.gp figures/style.gp
	@test -n "$(movie_$(FIDELITY)_$*_RUNS)" || { echo "error: campaigns/movie.toml has no series '$*'" >&2; exit 2; }
	@mkdir -p $(@D)
	@figures/movie.sh $(VIBROCHUTE) $(firstword $(movie_$(FIDELITY)_$*_RUNS)) $(basename $@) build/movie/$(FIDELITY)/$*
