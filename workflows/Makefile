# rcsph workflows: prep -> solve -> post with real file dependencies.
#
#   make -C workflows quick             coarse K2000-4.4 half model (README's main command)
#   make -C workflows k2000 s800        the paper's resolutions (10 mm half, 5 mm quarter)
#   make -C workflows variants          the paper's model variants for both specimens + compare
#   make -C workflows sweep DX="0.025 0.0125 0.01" -j2
#
# Interrupted runs continue: solve-or-resume.sh restarts rcsph-solve from the newest checkpoint
# of the run directory that verifies, so running make again does not start from zero. A run is
# complete when its summary.json exists (the solver writes it last).

ROOT   := $(abspath ..)
BIN    ?= $(ROOT)/target/release
PREP   := $(BIN)/rcsph-prep
SOLVE  := $(BIN)/rcsph-solve
POST   := $(BIN)/rcsph-post
OUT    ?= out
THREADS ?= 2
TOOLS  := $(PREP) $(SOLVE) $(POST)

.PHONY: quick k2000 s800 variants sweep tools clean
.SECONDARY:
.DELETE_ON_ERROR:

tools:
	cd $(ROOT) && cargo build --release --bins


# ---- one case = scene + overrides -> OUT/NAME/{particles.bin, run/, post.done}
# $(call case,NAME,SCENE,SETTINGS,LEVELS)
define case
$(OUT)/$(1)/particles.bin: $(2) | tools
	@mkdir -p $$(@D)
	$(PREP) $$< -o $$@ --vtk $(OUT)/$(1)/particles.vtu $(foreach s,$(3),--set $(s))
$(OUT)/$(1)/run/summary.json: $(OUT)/$(1)/particles.bin
	./solve-or-resume.sh $(SOLVE) $$< $(OUT)/$(1)/run --threads $(THREADS) --quiet
$(OUT)/$(1)/post.done: $(OUT)/$(1)/run/summary.json
	$(POST) $(OUT)/$(1)/run --levels $(4) --frames all
	@touch $$@
$(1): $(OUT)/$(1)/post.done
endef

K2000_LEVELS := 0.005,0.01
S800_LEVELS  := 0.004,0.008,0.011

# The main command: 25 mm particles, half model, long enough for the peak (28.8 ms with the
# fixed crack) and the rebound after it.
# QUICK_END and QUICK_EXTRA let tests run shorter or with more checkpoints.
QUICK_END ?= 0.04
QUICK_EXTRA ?=
QUICK_SET := numerics.dx=0.025 numerics.end_time=$(QUICK_END) output.frame_every=0.002 output.checkpoint_every=0.01 $(QUICK_EXTRA)
$(eval $(call case,quick,k2000-4.4.toml,$(QUICK_SET),$(K2000_LEVELS)))

$(eval $(call case,k2000,k2000-4.4.toml,,$(K2000_LEVELS)))
$(eval $(call case,s800,s800-3.5.toml,,$(S800_LEVELS)))

# ---- the paper's model variants
# K2000_SET / S800_SET add settings to every variant of that specimen, e.g. a coarse look:
#   make -C workflows variants OUT=out/coarse K2000_SET=numerics.dx=0.025 S800_SET=numerics.dx=0.01
K2000_SET ?=
S800_SET  ?=
V_DPPC     := model.average_velocity=false model.erosion=false
V_AVG      := model.average_velocity=true model.erosion=false
V_AVG_ERO  := model.average_velocity=true model.erosion=true
V_DP       := model.cap=false model.average_velocity=false model.erosion=false
VARIANTS   := dppc avg avg_ero dp
$(eval $(call case,k2000_dppc,k2000-4.4.toml,$(V_DPPC) $(K2000_SET),$(K2000_LEVELS)))
$(eval $(call case,k2000_avg,k2000-4.4.toml,$(V_AVG) $(K2000_SET),$(K2000_LEVELS)))
$(eval $(call case,k2000_avg_ero,k2000-4.4.toml,$(V_AVG_ERO) $(K2000_SET),$(K2000_LEVELS)))
$(eval $(call case,k2000_dp,k2000-4.4.toml,$(V_DP) $(K2000_SET),$(K2000_LEVELS)))
$(eval $(call case,s800_dppc,s800-3.5.toml,$(V_DPPC) $(S800_SET),$(S800_LEVELS)))
$(eval $(call case,s800_avg,s800-3.5.toml,$(V_AVG) $(S800_SET),$(S800_LEVELS)))
$(eval $(call case,s800_avg_ero,s800-3.5.toml,$(V_AVG_ERO) $(S800_SET),$(S800_LEVELS)))
$(eval $(call case,s800_dp,s800-3.5.toml,$(V_DP) $(S800_SET),$(S800_LEVELS)))

$(OUT)/compare_%.png: $(foreach v,$(VARIANTS),$(OUT)/%_$(v)/post.done)
	$(POST) compare $(foreach v,$(VARIANTS),$(OUT)/$*_$(v)/run) -o $@

variants: $(OUT)/compare_k2000.png $(OUT)/compare_s800.png

# ---- resolution sweep of K2000 (independent cases: use -j)
DX ?= 0.025 0.0125 0.01
SWEEP_CASES := $(foreach d,$(DX),sweep_dx$(d))
$(foreach d,$(DX),$(eval $(call case,sweep_dx$(d),k2000-4.4.toml,numerics.dx=$(d),$(K2000_LEVELS))))
sweep: $(foreach c,$(SWEEP_CASES),$(OUT)/$(c)/post.done)
	$(POST) compare $(foreach c,$(SWEEP_CASES),$(OUT)/$(c)/run) -o $(OUT)/compare_sweep.png

clean:
	rm -rf $(OUT)
