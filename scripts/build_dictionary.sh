#!/usr/bin/env bash
# Rebuild the shipped NGT dictionary (reactive_gest/dictionaries/ngt) from the vendored
# SiGML (data/ngt-sigml); tests/sigml/test_dictionary.py checks that the two agree.
set -euo pipefail
cd "$(dirname "$0")/.."
out=reactive_gest/dictionaries/ngt
find "$out" -name '*.qsl' -delete 2>/dev/null || true
.venv/bin/reactive-gest import data/ngt-sigml -o "$out" --quiet --report /dev/null
