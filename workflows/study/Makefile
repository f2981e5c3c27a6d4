# Issue 7: the speed-accuracy trade of the K2000-4.4 quick model (docs/tradeoffs.md).
#
#   make -C workflows/study resolution            dx sweep at eta 1.3, cfl 0.3
#   make -C workflows/study eta cfl               eta and cfl sweeps at dx = 25 mm
#   make -C workflows/study noerosion             25 and 16.7 mm without erosion
#   make -C workflows/study rate                  25 mm, erosion by the strain rate, three cfl values
#   make -C workflows/study quarter               25 mm as a quarter model (the quick look)
#   make -C workflows/study impactor              rigid flat impactor against a steel one of particles
#   make -C workflows/study corrected             25 and 16.7 mm with the corrected kernel gradient
#   make -C workflows/study tensionoff elastic    25, 16.7, 12.5 mm without tension damage / elastic
#   make -C workflows/study barcells              10 mm with composite instead of steel-only bar cells
#   make -C workflows/study barsteel              12.5 mm with 15 mm steel-only bars
#   make -C workflows/study composite             12.5 mm with composite D13 bar cells (the reading before 9.19)
#   make -C workflows/study steel25               25 mm with steel-alone D13 bar cells (as at 16.7 mm and finer)
#   make -C workflows/study aseps END=0.06         10 mm with model.artificial_stress_epsilon 0.15 (the default 0.3)
#   make -C workflows/study residual              25 mm to 60 ms: fy x1.25, x1.5, v0 3.11, 2.2 m/s, Cowper-Symonds
#                                                 steel; the scene and Cowper-Symonds at 16.7 mm; against
#                                                 Kishi's D1 (residual.py prints the table)
#   make -C workflows/study table                 out/table.md from every finished run
#   make -C workflows/study table EARLIER=F       ... and the rows in F of runs out/ no longer has
#   make -C workflows/study figures               history overlays, out/*.png, copied to docs/figures/study_*
#   make -C workflows/study pareto                wall time against peak error, out/pareto.png (after table)
#   make -C workflows/study pareto REFERENCE=finest   ... against the finest run where the three
#                                                 finest give no Richardson limit (table.sh)
#   make -C workflows/study resolution DXS="0.025 0.0125 0.01" -j2
#
# dx must divide the section (150 x 250 mm) and the length (2.4 m): 25, 16.67, 12.5, 10 mm do;
# 20 and 15 mm would round the section up to 160 x 260 and 165 x 255 mm.
#
# Every case is the default model of ../k2000-4.4.toml as it was until 2026-12-24 evening
# (BEFORE: the artificial stress, no bars' springs, a rate-independent steel, METHOD.md's
# crushing at sqrt(eps_cru); the scene has the springs and the Cowper-Symonds steel since,
# docs/validation.md "The defaults since 2026-12-24 evening", and crushing at eps_cru since
# 2026-12-25), so that the study's recorded numbers stay reproducible; `make ... BEFORE=` runs
# the scene as it is now. Each case is the half model run to END seconds, with
# one thread per case so that `-j2` runs two cases side by side; interrupted cases continue from
# their newest checkpoint (../solve-or-resume.sh). The table (table.sh) lists particles, steps,
# wall time, particle-steps/s, peak and residual deflection, time to peak and the energy
# error, and the error of each resolution run against the Richardson extrapolation of the
# three finest.

ROOT    := $(abspath ../..)
BEFORE  ?= model.artificial_stress=true model.bar_hourglass=0 materials.steel.cowper_symonds_c= materials.steel.cowper_symonds_p= model.crushing_strain=sqrt_eps_cru
BIN     ?= $(ROOT)/target/release
SCENE   := $(ROOT)/workflows/k2000-4.4.toml
OUT     ?= out
END     ?= 0.055
THREADS ?= 1
DXS     ?= 0.025 0.0166666666666667 0.0125
ETAS    ?= 1.2 1.5
CFLS    ?= 0.1 0.5

.PHONY: residual resolution eta cfl noerosion rate quarter impactor corrected tensionoff elastic barcells barsteel composite steel25 aseps table figures pareto tools
.SECONDARY:
.DELETE_ON_ERROR:

tools:
	cd $(ROOT) && cargo build --release --bins

# $(call case,NAME,SETTINGS)
define case
$(OUT)/$(1)/particles.bin: $(SCENE) | tools
	@mkdir -p $$(@D)
	$(BIN)/rcsph-prep $$< -o $$@ --set numerics.end_time=$(END) --set output.frame_every=0.005 --set output.checkpoint_every=0.005 $(foreach s,$(BEFORE) $(2),--set $(s))
$(OUT)/$(1)/run/summary.json: $(OUT)/$(1)/particles.bin
	$(ROOT)/workflows/solve-or-resume.sh $(BIN)/rcsph-solve $$< $(OUT)/$(1)/run --threads $(THREADS) --quiet
endef

name = dx$(1)_eta$(2)_cfl$(3)
RES_CASES := $(foreach d,$(DXS),$(call name,$(d),1.3,0.3))
ETA_CASES := $(foreach e,$(ETAS),$(call name,0.025,$(e),0.3))
CFL_CASES := $(foreach c,$(CFLS),$(call name,0.025,1.3,$(c)))
$(foreach d,$(DXS),$(eval $(call case,$(call name,$(d),1.3,0.3),numerics.dx=$(d))))
$(foreach e,$(ETAS),$(eval $(call case,$(call name,0.025,$(e),0.3),numerics.dx=0.025 numerics.eta=$(e))))
$(foreach c,$(CFLS),$(eval $(call case,$(call name,0.025,1.3,$(c)),numerics.dx=0.025 numerics.cfl=$(c))))

# The same resolutions without erosion (the paper's "DPPC + average velocity" variant).
NOERO_DXS ?= 0.025 0.0166666666666667
NOERO_CASES := $(foreach d,$(NOERO_DXS),$(call name,$(d),1.3,0.3)_noerosion)
$(foreach d,$(NOERO_DXS),$(eval $(call case,$(call name,$(d),1.3,0.3)_noerosion,numerics.dx=$(d) model.erosion=false)))

# The erosion criterion read as a rate (model.erosion_strain = "rate", docs/model.md 21) at the
# cfl values of the sweep: does the answer still depend on the step? RATE_TIMES are its
# erosion_time: 1 us (the default: the 10 mm model's step) and the 25 mm model's own step.
RATE_DXS ?= 0.025
RATE_CFLS ?= 0.1 0.3 0.5
RATE_TIMES ?= 1e-6 2.36e-6
RATE_CASES := $(foreach d,$(RATE_DXS),$(foreach t,$(RATE_TIMES),$(foreach c,$(RATE_CFLS),$(call name,$(d),1.3,$(c))_rate$(t))))
$(foreach d,$(RATE_DXS),$(foreach t,$(RATE_TIMES),$(foreach c,$(RATE_CFLS),$(eval $(call case,$(call name,$(d),1.3,$(c))_rate$(t),numerics.dx=$(d) numerics.cfl=$(c) model.erosion_strain="rate" model.erosion_time=$(t))))))
rate: $(foreach c,$(RATE_CASES),$(OUT)/$(c)/run/summary.json)

# What the residual deflection tracks (docs/validation.md, "What the residual deflection
# tracks"): the 25 mm default to 60 ms with the bars' yield stress x1.25 and x1.5, the impact
# speed for a half and a quarter of the energy, and the steel rate-dependent (Cowper-Symonds,
# Jones's mild steel C = 40.4 /s, P = 5; docs/model.md 22), and the scene and the rate law at
# 16.7 mm; frames every 2 ms. residual.py
# prints the table against Kishi's D1 for each case's P_us and energy.
RESID := numerics.dx=0.025 numerics.end_time=0.06 output.frame_every=0.002 output.checkpoint_every=0.01
# $(call rcase,NAME,SETTINGS)
define rcase
$(OUT)/residual_$(1)/particles.bin: $(SCENE) | tools
	@mkdir -p $$(@D)
	$(BIN)/rcsph-prep $$< -o $$@ $(foreach s,$(BEFORE) $(RESID) $(2),--set $(s))
$(OUT)/residual_$(1)/run/summary.json: $(OUT)/residual_$(1)/particles.bin
	$(ROOT)/workflows/solve-or-resume.sh $(BIN)/rcsph-solve $$< $$(@D) --threads $(THREADS) --quiet
endef
RESID_CASES := base fy1.25 fy1.5 v3.11 v2.2 cs40.4_5 steel steel_line dx16.7_base dx16.7_cs40.4_5 dx16.7_line dx16.7_hg1 dx16.7_cs40.4_5_hg1
$(eval $(call rcase,base,))
$(eval $(call rcase,fy1.25,materials.steel.yield_stress=457.5e6))
$(eval $(call rcase,fy1.5,materials.steel.yield_stress=549e6))
$(eval $(call rcase,v3.11,impactor.velocity=3.111))
$(eval $(call rcase,v2.2,impactor.velocity=2.2))
$(eval $(call rcase,cs40.4_5,materials.steel.cowper_symonds_c=40.4 materials.steel.cowper_symonds_p=5))
# The D13 bars as steel alone (steel fraction 0.21 at 25 mm), the particle they are at 16.7 mm
# and finer.
$(eval $(call rcase,steel,model.steel_cell_fraction=0.2))
# ... and as bars that strain along their own line (model.bar_strain = "line", docs/model.md 23).
$(eval $(call rcase,steel_line,model.steel_cell_fraction=0.2 model.bar_strain=line))
# The scene's case and the rate law at 16.7 mm (a later --set wins over RESID's dx).
$(eval $(call rcase,dx16.7_base,numerics.dx=0.0166666666666667))
$(eval $(call rcase,dx16.7_cs40.4_5,numerics.dx=0.0166666666666667 materials.steel.cowper_symonds_c=40.4 materials.steel.cowper_symonds_p=5))
$(eval $(call rcase,dx16.7_line,numerics.dx=0.0166666666666667 model.bar_strain=line))
# The bars' hourglass springs in place of the artificial stress (docs/model.md 24), without and
# with the rate law: does a bar without the period-2 zigzag keep whole under the law?
HG1 := model.artificial_stress=false model.bar_hourglass=1
$(eval $(call rcase,dx16.7_hg1,numerics.dx=0.0166666666666667 $(HG1)))
$(eval $(call rcase,dx16.7_cs40.4_5_hg1,numerics.dx=0.0166666666666667 $(HG1) materials.steel.cowper_symonds_c=40.4 materials.steel.cowper_symonds_p=5))
residual: $(foreach c,$(RESID_CASES),$(OUT)/residual_$(c)/run/summary.json)
	python3 residual.py $(OUT) $(BIN)/rcsph-solve

# 12.5 mm with the D13 bars as composite cells (steel fraction 0.85), the reading before
# docs/model.md 9.19: the run of docs/tradeoffs.md, "12.5 mm with the fixed crack".
$(eval $(call case,$(call name,0.0125,1.3,0.3)_composite,numerics.dx=0.0125 model.steel_cell_fraction=1.0))
composite: $(OUT)/$(call name,0.0125,1.3,0.3)_composite/run/summary.json

# 25 mm with the D13 bars as scaled steel alone (steel fraction 0.21, below the default
# steel_cell_fraction of 0.3, so composite by default): with it the bars are the same kind of
# particle at 25, 16.7, 12.5 and 10 mm, a fourth point for the Richardson step of
# docs/tradeoffs.md ("Four steel-alone points").
$(eval $(call case,$(call name,0.025,1.3,0.3)_steel,numerics.dx=0.025 model.steel_cell_fraction=0.2))
steel25: $(OUT)/$(call name,0.025,1.3,0.3)_steel/run/summary.json

# The 10 mm default with half the artificial stress's epsilon (0.15): at 10 ms it leaves a third
# of the bars' period-2 zigzag and of the artificial stress's work, the same deflection
# (docs/validation.md, "The bars' strain and their own length"); to END (0.06 for the residual).
$(eval $(call case,dx0.01_as0.15,numerics.dx=0.01 model.artificial_stress_epsilon=0.15))
aseps: $(OUT)/dx0.01_as0.15/run/summary.json

# The corrected kernel gradient (numerics.kernel_correction, docs/model.md 15).
CORR_DXS ?= 0.025 0.0166666666666667
CORR_CASES := $(foreach d,$(CORR_DXS),$(call name,$(d),1.3,0.3)_corrected)
$(foreach d,$(CORR_DXS),$(eval $(call case,$(call name,$(d),1.3,0.3)_corrected,numerics.dx=$(d) numerics.kernel_correction=true)))

# What converges with dx and what does not (docs/validation.md, "Third look"): the same beam
# without tension damage (the cone still caps the tension at st), to 30 ms, and made elastic in
# effect (strengths x1000, erosion off), to 4 ms. Later settings override END.
TOFF_DXS ?= 0.025 0.0166666666666667 0.0125
TOFF_CASES := $(foreach d,$(TOFF_DXS),$(call name,$(d),1.3,0.3)_tensionoff)
$(foreach d,$(TOFF_DXS),$(eval $(call case,$(call name,$(d),1.3,0.3)_tensionoff,numerics.dx=$(d) model.tension_damage="off" numerics.end_time=0.03)))
ELASTIC := materials.concrete.tensile_strength=3e9 materials.concrete.compressive_strength=3e10 model.erosion=false
ELASTIC_CASES := $(foreach d,$(TOFF_DXS),$(call name,$(d),1.3,0.3)_elastic)
$(foreach d,$(TOFF_DXS),$(eval $(call case,$(call name,$(d),1.3,0.3)_elastic,numerics.dx=$(d) $(ELASTIC) numerics.end_time=0.004 output.frame_every=0.001)))

# The quarter model (dx must give an even number of particles across the 150 mm width: 25, 12.5,
# 6.25 mm). The finer reference point of the resolution sweep is the 6.25 mm quarter model
# (dt 3.97e-7 s, so about 100 000 steps to 40 ms; its first 2 600 steps ran at 7.8 steps/s on
# two threads, 2026-12-25, which makes about 3.6 h):
#   make quarter QUARTER_DXS=0.00625 END=0.04 THREADS=2
QUARTER_DXS ?= 0.025
QUARTER_CASES := $(foreach d,$(QUARTER_DXS),$(call name,$(d),1.3,0.3)_quarter)
$(foreach d,$(QUARTER_DXS),$(eval $(call case,$(call name,$(d),1.3,0.3)_quarter,numerics.dx=$(d) model.symmetry=quarter)))

# Rigid against deformable impactor, both with a flat 200 x 150 mm face, 300 kg at 4.4 m/s, at
# 25 mm: the rigid flat impactor of the scene, and an elastic steel box of particles of the same
# face and mass (200 x 150 x 1275 mm) in its place, once bonded to the beam through the SPH sums
# and once meeting it by contact between bodies.
FLAT := impactor.shape="flat" impactor.size=[0.2,0.15]
$(eval $(call case,$(call name,0.025,1.3,0.3)_rigidflat,numerics.dx=0.025 $(FLAT)))
$(OUT)/steelbox.toml: $(SCENE)
	@mkdir -p $(@D)
	awk '/^\[impactor\]/ { skip = 1; next } /^\[/ { skip = 0 } !skip' $< > $@
	printf '%s\n' '' '[materials.impactor_steel]' 'model = "elastic"' 'density = 7850.0' \
	  'youngs_modulus = 206e9' 'poisson_ratio = 0.3' '' '[[bodies]]' 'name = "impactor"' \
	  'material = "impactor_steel"' \
	  'shape = { type = "box", min = [-0.1, -0.075, 0.25], max = [0.1, 0.075, 1.525] }' \
	  'velocity = [0.0, 0.0, -4.4]' >> $@
# $(call boxcase,SUFFIX,SETTINGS): the steel box of particles with extra settings.
define boxcase
$(OUT)/$(call name,0.025,1.3,0.3)_$(1)/particles.bin: $(OUT)/steelbox.toml | tools
	@mkdir -p $$(@D)
	$(BIN)/rcsph-prep $$< -o $$@ --set numerics.end_time=$(END) --set output.frame_every=0.005 --set output.checkpoint_every=0.005 --set numerics.dx=0.025 $(foreach s,$(BEFORE) $(2),--set $(s))
$(OUT)/$(call name,0.025,1.3,0.3)_$(1)/run/summary.json: $(OUT)/$(call name,0.025,1.3,0.3)_$(1)/particles.bin
	$(ROOT)/workflows/solve-or-resume.sh $(BIN)/rcsph-solve $$< $(OUT)/$(call name,0.025,1.3,0.3)_$(1)/run --threads $(THREADS) --quiet
endef
# Bonded to the beam through the SPH sums (the default), and meeting it by contact between
# bodies (model.body_interaction = "contact", docs/model.md 17).
$(eval $(call boxcase,steelbox,))
$(eval $(call boxcase,steelboxcontact,model.body_interaction="contact"))
impactor: $(foreach c,rigidflat steelbox steelboxcontact,$(OUT)/$(call name,0.025,1.3,0.3)_$(c)/run/summary.json)

# $(call barcase,D,DX,END,EVERY,SETTINGS): the beam with its D13 bars drawn as D mm bars of the
# same E A, fy A and mass per length (E, fy and density times (13/D)^2), at DX to END with frames
# and checkpoints every EVERY seconds; the case is $(OUT)/dxDX_eta1.3_cfl0.3_barD.
define barcase
$(OUT)/bar$(1).toml: $(SCENE)
	@mkdir -p $$(@D)
	awk -v d="0.0$(1)" -v r="$$$$(awk 'BEGIN { printf "%.10f", (13 / $(1)) ^ 2 }')" ' \
	  /^\[\[beam.bars\]\]/ { bar = 1 } /^\[/ && !/^\[\[beam.bars\]\]/ { bar = 0 } \
	  bar && /^diameter/ { print "diameter = " d; next } bar && /^material/ { print "material = \"bar13\""; next } \
	  { print } \
	  END { printf "\n[materials.bar13]\nmodel = \"von_mises\"\ndensity = %.6f\nyoungs_modulus = %.6e\npoisson_ratio = 0.3\nyield_stress = %.6e\n", 7850 * r, 202e9 * r, 366e6 * r }' $$< > $$@
$(OUT)/$(call name,$(2),1.3,0.3)_bar$(1)/particles.bin: $(OUT)/bar$(1).toml | tools
	@mkdir -p $$(@D)
	$(BIN)/rcsph-prep $$< -o $$@ --set numerics.dx=$(2) --set numerics.end_time=$(3) --set output.frame_every=$(4) --set output.checkpoint_every=$(4) $(foreach s,$(BEFORE) $(5),--set $(s))
$(OUT)/$(call name,$(2),1.3,0.3)_bar$(1)/run/summary.json: $(OUT)/$(call name,$(2),1.3,0.3)_bar$(1)/particles.bin
	$(ROOT)/workflows/solve-or-resume.sh $(BIN)/rcsph-solve $$< $$(@D) --threads $(THREADS) --quiet
endef

# The 10 mm beam with 11 mm bars, to 20 ms: at 10 mm a D13 bar overfills its cell (f = 1.33)
# and is a steel-only von Mises particle; an 11 mm one (f = 0.95) is, with the steel cell
# fraction at 1, a composite cell whose steel carries stress along the bar (docs/model.md 9.14),
# as D13 was from 25 to 12.5 mm before docs/model.md 9.19.
$(eval $(call barcase,11,0.01,0.02,0.0025,model.steel_cell_fraction=1.0))
barcells: $(OUT)/$(call name,0.01,1.3,0.3)_bar11/run/summary.json

# The 12.5 mm beam the other way round: 15 mm bars overfill their cells (steel-only particles)
# where D13 was a composite cell (docs/tradeoffs.md, "12.5 mm with the fixed crack"); the links
# move in to 26.5 mm cover so that they still clear the wider bars. To BAR15_END. Since
# docs/model.md 9.19 the D13 bars are steel alone at 12.5 mm too.
BAR15_END ?= 0.036
$(eval $(call barcase,15,0.0125,$(BAR15_END),0.005,beam.stirrups.cover=0.0265))
barsteel: $(OUT)/$(call name,0.0125,1.3,0.3)_bar15/run/summary.json

resolution: $(foreach c,$(RES_CASES),$(OUT)/$(c)/run/summary.json)
noerosion: $(foreach c,$(NOERO_CASES),$(OUT)/$(c)/run/summary.json)
eta: $(foreach c,$(ETA_CASES),$(OUT)/$(c)/run/summary.json)
cfl: $(foreach c,$(CFL_CASES),$(OUT)/$(c)/run/summary.json)

quarter: $(foreach c,$(QUARTER_CASES),$(OUT)/$(c)/run/summary.json)
corrected: $(foreach c,$(CORR_CASES),$(OUT)/$(c)/run/summary.json)
tensionoff: $(foreach c,$(TOFF_CASES),$(OUT)/$(c)/run/summary.json)
elastic: $(foreach c,$(ELASTIC_CASES),$(OUT)/$(c)/run/summary.json)

# EARLIER: files of rows (table.sh's OUT/rows.txt) of runs made elsewhere, e.g. the committed
# ../../docs/figures/study_rows_2026-12-13.txt (or the study_rows.txt that `pareto` copies
# there), so that a study can grow by one resolution at a time.
EARLIER ?=
table:
	./table.sh $(OUT) $(EARLIER) > $(OUT)/table.md
	cat $(OUT)/table.md

# Mid-span histories of the finished runs of each sweep on one plot (rcsph-post compare), with
# the peaks in a CSV beside each figure. The 25 mm, eta 1.3, cfl 0.3 run is in every overlay.
BASE := $(OUT)/$(call name,0.025,1.3,0.3)/run
FIGDIR ?= $(ROOT)/docs/figures
figures: | tools
	@set -e; fig() { name=$$1; shift; [ $$# -gt 0 ] || { echo "figures: no runs for $$name, skipped"; return 0; }; \
	  $(BIN)/rcsph-post compare -o $(OUT)/$$name.png "$$@"; mkdir -p $(FIGDIR); \
	  cp $(OUT)/$$name.png $(FIGDIR)/study_$$name.png; cp $(OUT)/$$name.csv $(FIGDIR)/study_$$name.csv; }; \
	fig resolution $(wildcard $(OUT)/dx*_eta1.3_cfl0.3/run); \
	fig eta $(wildcard $(BASE) $(OUT)/dx0.025_eta1.[25]_cfl0.3/run); \
	fig cfl $(wildcard $(BASE) $(OUT)/dx0.025_eta1.3_cfl0.[15]/run); \
	fig variants $(wildcard $(BASE) $(OUT)/*_noerosion/run $(OUT)/*_quarter/run); \
	fig impactor $(wildcard $(OUT)/*_rigidflat/run $(OUT)/*_steelbox/run $(OUT)/*_steelboxcontact/run); \
	fig corrected $(wildcard $(OUT)/*_corrected/run); \
	fig tensionoff $(wildcard $(OUT)/*_tensionoff/run)

# Wall time against the error of the peak for every finished run (the reference is table.sh's
# Richardson limit of the three finest resolution runs, or with REFERENCE=finest, where there
# is none, the finest run's peak), with its Pareto front. REFERENCE reaches table.sh through
# the environment (make exports variables set on its command line).
pareto: table | tools
	@[ -f $(OUT)/pareto.csv ] || { echo "pareto: no Richardson reference (see $(OUT)/table.md; REFERENCE=finest takes the finest run)"; exit 1; }
	$(BIN)/rcsph-post pareto $(OUT)/pareto.csv -o $(OUT)/pareto.png
	mkdir -p $(FIGDIR)
	cp $(OUT)/pareto.png $(FIGDIR)/study_pareto.png; cp $(OUT)/pareto.csv $(FIGDIR)/study_pareto.csv
	cp $(OUT)/pareto.front.csv $(FIGDIR)/study_pareto.front.csv
	cp $(OUT)/rows.txt $(FIGDIR)/study_rows.txt
