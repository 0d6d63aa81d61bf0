# Two commands for a fresh clone: `make demo` (Python 3.13) and `make test` (Python 3.11 and
# 3.13). tools/find_python.sh finds each Python on PATH or through pyenv.
#
# One environment per Blender, each with its own bpy module:
#   .venv      Python 3.11, bpy 5.0.1, numpy 1.26.4 (requirements.txt): development, `make
#              package`, the core and the Blender-side unit tests (e2e and packaging run on
#              4.2, 4.5 and 5.3, which keeps `make test` under 30 minutes on 2 cores)
#   .venv-4.2  Python 3.11, bpy 4.2.23, numpy 1.26.4 (Blender 4.2 LTS)
#   .venv-4.5  Python 3.11, bpy 4.5.17, numpy 1.26.4 (Blender 4.5 LTS)
#   .venv-5.3  Python 3.13, bpy 5.3.1, numpy 2 (the current Blender): `make demo`, and the
#              whole suite again, the core on numpy 2
# .venv-X.Y takes requirements-X.Y.txt and every other pin of requirements.txt.
VENV := .venv
PY := $(VENV)/bin/python
OUT ?= out/demo
FIND_PYTHON := sh tools/find_python.sh
SHARED_PINS = sed '/^bpy==/d;/^numpy==/d' requirements.txt
# The Blender-side tests; on 5.0 and 5.3 the core tests run as well (numpy 1.26 and 2).
BLENDER_TESTS := tests/blender tests/e2e tests/packaging
# Every Blender installs the zips that `make package` ships, built with 5.0's extension CLI.
BUILD_WITH := GAIT_BUILD_PYTHON=$(abspath $(PY))

.PHONY: demo test test-5.0 test-4.2 test-4.5 test-5.3 lint bench package clean

$(VENV)/installed: requirements.txt
	py=$$($(FIND_PYTHON) 3.11) && $$py -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.txt
	touch $@

.venv-4.2/installed .venv-4.5/installed: PYTHON_VERSION := 3.11
.venv-5.3/installed: PYTHON_VERSION := 3.13
.venv-%/installed: requirements-%.txt requirements.txt
	py=$$($(FIND_PYTHON) $(PYTHON_VERSION)) && $$py -m venv $(@D)
	$(@D)/bin/python -m pip install --quiet --upgrade pip
	$(SHARED_PINS) > $(@D)/requirements-shared.txt
	$(@D)/bin/python -m pip install --quiet -r $< -r $(@D)/requirements-shared.txt
	touch $@

demo: .venv-5.3/installed
	.venv-5.3/bin/python batch.py demo --out $(OUT)

test: lint test-5.0 test-4.2 test-4.5 test-5.3

lint: $(VENV)/installed
	$(PY) -m ruff check .

test-5.0: $(VENV)/installed
	$(PY) -m pytest -q tests/core tests/blender

test-4.2 test-4.5: test-%: .venv-%/installed $(VENV)/installed
	$(BUILD_WITH) .venv-$*/bin/python -m pytest -q $(BLENDER_TESTS)

test-5.3: .venv-5.3/installed $(VENV)/installed
	$(BUILD_WITH) .venv-5.3/bin/python -m pytest -q

bench: $(VENV)/installed
	$(PY) benchmarks/analogy_core.py
	$(PY) benchmarks/startup.py

# One zip per platform into build/, wheels fetched into wheels/.
package: $(VENV)/installed
	$(PY) tools/build_extension.py

clean:
	rm -rf $(VENV) .venv-4.2 .venv-4.5 .venv-5.3 out build wheels
