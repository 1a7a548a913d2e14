# Two commands do all set-up on a fresh machine:
#   make demo   - create .venv, install microswim, run the default scenario, write out/demo.nc and out/demo.png
#   make test   - create .venv, install microswim with its test tools, install Debian's chromium for
#                 the viewer's browser test where it can (tools/ensure_chromium.sh says what it did),
#                 run the test suite (the documentation site's strict build included: tests/test_docs.py)
#   make docs   - build the documentation site into site/ (warnings are errors)
PYTHON ?= python3
VENV   ?= .venv
BIN     = $(VENV)/bin

.PHONY: venv demo test docs clean

$(BIN)/microswim: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(BIN)/microswim

venv: $(BIN)/microswim

demo: venv
	mkdir -p out
	$(BIN)/microswim run examples/helical_swimmer.toml -o out/demo.nc --overwrite
	$(BIN)/microswim plot out/demo.nc -o out/demo.png
	$(BIN)/microswim info out/demo.nc

test: venv
	@tools/ensure_chromium.sh
	$(BIN)/python -m pytest -n 2 tests

docs: venv
	NO_MKDOCS_2_WARNING=1 $(BIN)/python -m mkdocs build --strict --site-dir site

clean:
	rm -rf $(VENV) out site .cache tutorial_output
