# Two commands for a fresh clone: `make demo` and `make test`.
PYTHON ?= python3.11
VENV := .venv
PY := $(VENV)/bin/python
OUT ?= out/demo

.PHONY: demo test lint bench clean

$(VENV)/installed: requirements.txt
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.txt
	touch $@

demo: $(VENV)/installed
	$(PY) batch.py demo --out $(OUT)

test: $(VENV)/installed
	$(PY) -m ruff check .
	$(PY) -m pytest -q

bench: $(VENV)/installed
	$(PY) benchmarks/analogy_core.py

clean:
	rm -rf $(VENV) out build
