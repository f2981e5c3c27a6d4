# Top-level entry points. `make quick` runs the bundled example; `make test` runs every test.
.PHONY: quick test venv build

PYTHON ?= python3
VENV := .venv

build:
	cargo build --release --workspace --bins

# Readers for the VTK round-trip tests (meshio, pyvista); made here so a fresh machine needs nothing.
$(VENV)/.ok: tests/python/requirements.txt
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt
	touch $@

venv: $(VENV)/.ok

test: venv
	RCSPH_PYTHON=$(CURDIR)/$(VENV)/bin/python cargo test --workspace --release

quick: build
	$(MAKE) -C workflows quick
