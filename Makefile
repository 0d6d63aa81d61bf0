# Two commands for a fresh clone: `make demo` and `make test`.
PYTHON ?= python3.11
VENV := .venv
PY := $(VENV)/bin/python
OUT ?= out/demo

.PHONY: demo test lint bench package clean

$(VENV)/installed: requirements.txt
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.txt
	touch $@

# Blender 4.2 LTS: the same pins with bpy 4.2; the Blender-side tests run on it as well,
# installing the zips built with 5.0's extension CLI (the ones `make package` ships).
VENV42 := .venv-4.2
PY42 := $(VENV42)/bin/python
TESTS_ON_42 = $(wildcard tests/blender tests/e2e tests/packaging)

$(VENV42)/installed: requirements.txt requirements-4.2.txt
	$(PYTHON) -m venv $(VENV42)
	$(PY42) -m pip install --quiet --upgrade pip
	sed '/^bpy==/d' requirements.txt > $(VENV42)/requirements-shared.txt
	$(PY42) -m pip install --quiet -r requirements-4.2.txt -r $(VENV42)/requirements-shared.txt
	touch $@

demo: $(VENV)/installed
	$(PY) batch.py demo --out $(OUT)

test: $(VENV)/installed $(VENV42)/installed
	$(PY) -m ruff check .
	$(PY) -m pytest -q
	GAIT_BUILD_PYTHON=$(abspath $(PY)) $(PY42) -m pytest -q $(TESTS_ON_42)

bench: $(VENV)/installed
	$(PY) benchmarks/analogy_core.py

# One zip per platform into build/, wheels fetched into wheels/.
package: $(VENV)/installed
	$(PY) tools/build_extension.py

clean:
	rm -rf $(VENV) $(VENV42) out build wheels
