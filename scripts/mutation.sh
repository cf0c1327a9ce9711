#!/usr/bin/env bash
# Mutation testing of the compute core with mutmut, one module at a time.
#
#   bash scripts/mutation.sh                 # every module below, smallest first
#   bash scripts/mutation.sh persistence     # one module (or several), by the names below
#   bash scripts/mutation.sh --list          # the modules and the tests each one runs
#
# Each module runs in its own scratch copy (build/mutation/<module>/: sfwidgets, tests and a
# setup.cfg that names the file to mutate and the test files that cover it), under nice -n 10
# (MUTATION_NICE=15 for 15),
# with one worker unless MUTATION_CHILDREN says otherwise. mutmut first runs the module's tests
# once to learn which test calls which function; each mutant then runs only the tests that
# reach the mutated function. The result per module is build/mutation/<module>.txt: the
# score line and every surviving mutant with its diff. Rerunning resumes: mutants already
# judged are not run again (delete build/mutation/<module>/ to start over).
# Hypothesis runs derandomized (CI=1), so a mutant meets the same examples on every run; tests
# marked slow (the long kill and fuzz loops) and SUBPROCESS_TESTS are left out.
#
#   PYTHON=/path/to/venv/bin/python bash scripts/mutation.sh journal   # another venv (default: ./.venv)
#   MUTATION_SAMPLE='*__mutmut_*0' bash scripts/mutation.sh tugging   # a sample: mutants by name
#   MUTATION_ISOLATION=forkserver bash scripts/mutation.sh subdivision  # fresh caches per mutant
#   MUTATION_TIMEOUT=8 bash scripts/mutation.sh refinement  # a looser per-mutant time limit
# runs only the mutants whose name matches the glob (or one of several, space-separated) (mutmut numbers each function's mutants
# 1, 2, ...: '*0' is about one in ten, spread over every function). mutmut reruns the named
# mutants even when already judged. The report counts the mutants not run apart.
# A mutant that runs longer than MUTATION_TIMEOUT (default 4) times (the clean run's time of its
# tests + 10 s) of wall clock is stopped and counted as killed by timeout (mutmut's own limit:
# timeout_multiplier x (time + timeout_constant), SIGXCPU from a watchdog thread; twice that of
# CPU time). The 10 s are each mutant run's own pytest start and collection, which the clean
# times do not include (with mutmut's 1 s, a mutant of a function whose tests take 1 s timed out
# at 9 s on a loaded machine while it survived). A mutant that makes the code loop for ever is
# a bug the tests noticed; the report lists every timeout, to be checked by hand.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
# the Python that has mutmut and the test dependencies: $PYTHON, else the repository's .venv
PY=${PYTHON:-$ROOT/.venv/bin/python}
if [ ! -x "$PY" ]; then
  echo "mutation.sh: no Python at $PY; make the repository's .venv or set PYTHON=/path/to/python" >&2
  exit 2
fi
MUTMUT="$(dirname "$PY")/mutmut"
OUT=${MUTATION_DIR:-$ROOT/build/mutation}
CHILDREN=${MUTATION_CHILDREN:-1}
TIMEOUT=${MUTATION_TIMEOUT:-4}

# module name | file to mutate | the test files that cover it (no subprocess or browser tests:
# those import the installed sfwidgets, not the mutated copy)
MODULES=(
  "simplex|sfwidgets/geometry/simplex.py|tests/test_simplex.py tests/test_subdivision.py tests/test_tugging.py"
  "diffusion|sfwidgets/authoring/diffusion.py|tests/test_authoring.py"
  "sampling|sfwidgets/ops/sampling.py|tests/test_sampling.py"
  "reconstruction|sfwidgets/authoring/reconstruction.py|tests/test_complex.py tests/test_subdivision.py tests/test_authoring.py"
  "tug_scalar|sfwidgets/ops/tug_scalar.py|tests/test_tugging.py tests/test_tug_js.py"
  "drawing|sfwidgets/geometry/drawing.py|tests/test_svg_read.py tests/test_rendering.py tests/test_family.py"
  "rendering|sfwidgets/geometry/rendering.py|tests/test_rendering.py tests/test_reliability_intrinsic.py"
  "registration|sfwidgets/geometry/registration.py|tests/test_registration.py tests/test_mutation_kills_registration.py"
  "svg_read|sfwidgets/geometry/svg_read.py|tests/test_svg_read.py tests/test_reliability_svg.py"
  "svg_write|sfwidgets/geometry/svg_write.py|tests/test_svg_read.py tests/test_reliability_svg.py tests/test_reliability_data.py tests/test_morphing.py tests/test_reliability_args.py tests/test_mutation_kills_svg_write.py"
  "surrogate|sfwidgets/authoring/surrogate.py|tests/test_strategy_surrogate.py tests/test_authoring.py tests/test_surrogate_metric.py"
  "metric|sfwidgets/authoring/metric.py|tests/test_surrogate_metric.py tests/test_family_surrogate_option.py"
  "contacts|sfwidgets/authoring/contacts.py|tests/test_contacts.py tests/test_family_surrogate_option.py"
  "projection|sfwidgets/ops/projection.py|tests/test_projection.py tests/test_mutation_kills_projection.py"
  "tugging|sfwidgets/ops/tugging.py|tests/test_tugging.py tests/test_tug_js.py tests/test_mutation_kills_tugging.py"
  "subdivision|sfwidgets/geometry/subdivision.py|tests/test_subdivision.py tests/test_authoring.py tests/test_mutation_kills_subdivision.py"
  "morphing|sfwidgets/ops/morphing.py|tests/test_morphing.py tests/test_mutation_kills_morphing.py"
  "imagespace|sfwidgets/ops/imagespace.py|tests/test_projection.py tests/test_tugging.py tests/test_mutation_kills_projection.py"
  "complex|sfwidgets/complex.py|tests/test_complex.py tests/test_union.py tests/test_mutation_kills_complex.py"
  "persistence|sfwidgets/persistence.py|tests/test_reliability_files.py tests/test_family.py tests/test_composite_files.py tests/test_reliability_data.py tests/test_mutation_kills_persistence.py"
  "journal|sfwidgets/journal.py|tests/test_reliability_files.py tests/test_family.py tests/test_composite_files.py tests/test_reliability_data.py tests/test_mutation_kills_journal.py"
  "fileio|sfwidgets/fileio.py|tests/test_reliability_files.py tests/test_family.py tests/test_composite_files.py tests/test_reliability_data.py tests/test_mutation_kills_journal.py tests/test_mutation_kills_fileio.py"
  "questions|sfwidgets/authoring/questions.py|tests/test_authoring.py tests/test_strategy_surrogate.py tests/test_family.py tests/test_refinement.py tests/test_mutation_kills_questions.py tests/test_surrogate_metric.py"
  "sample_points|sfwidgets/authoring/sample_points.py|tests/test_authoring.py tests/test_refinement.py tests/test_mutation_kills_sample_points.py"
  "refinement|sfwidgets/authoring/refinement.py|tests/test_refinement.py tests/test_authoring.py tests/test_mutation_kills_refinement.py"
  "cutting|sfwidgets/authoring/cutting.py|tests/test_refinement.py tests/test_authoring.py tests/test_mutation_kills_cutting.py"
  "attachment|sfwidgets/geometry/correspondence/attachment.py|tests/test_correspond_attachment.py"
  "fixes|sfwidgets/geometry/correspondence/fixes.py|tests/test_correspond_fixes.py"
  "confidence|sfwidgets/geometry/correspondence/confidence.py|tests/test_correspond_confidence.py"
  "dense|sfwidgets/geometry/correspondence/dense.py|tests/test_correspond_dense.py tests/test_correspond.py"
  "roundness|sfwidgets/geometry/correspondence/roundness.py|tests/test_correspond_roundness.py tests/test_correspond.py"
  "curve_edits|sfwidgets/importing/curve_edits.py|tests/test_import_curve_edits.py tests/test_correspond_import.py tests/test_mutation_kills_curve_edits.py tests/test_import_undo.py"
  "undo_steps|sfwidgets/importing/undo_steps.py|tests/test_import_undo.py tests/test_import_curve_edits.py"
)

# tests whose work runs in a child process: it imports the unmutated copy, so they cannot kill a
# mutant, and they take minutes
SUBPROCESS_TESTS="tests/test_reliability_files.py::test_kill_during_a_loop_of_saves_always_leaves_a_loadable_file
tests/test_family.py::test_kill_during_session_loses_no_answer
tests/test_composite_files.py::test_sigkilled_union_loses_no_acknowledged_answer"

# tests that check a warning's stack level (it points at the caller's line): under mutmut every
# mutated function is called through a trampoline, one frame more, so they fail on the clean code
# and mutmut stops. They are left out; a stacklevel mutant then survives and is checked by hand.
STACKLEVEL_TESTS="tests/test_reliability_files.py::test_torn_last_line_is_dropped_and_later_answers_are_not_glued_to_it
tests/test_reliability_files.py::test_kill_between_the_rename_and_the_new_journal_does_not_replay_twice
tests/test_mutation_kills_journal.py::test_a_journal_that_cannot_be_started_warns_at_the_users_load
tests/test_mutation_kills_journal.py::test_loading_from_a_read_only_place_warns_at_the_users_load"

list() { for m in "${MODULES[@]}"; do IFS='|' read -r name file tests <<<"$m"; echo "$name: $file <- $tests"; done; }
if [ "${1:-}" = "--list" ]; then list; exit 0; fi

run_module() {
  local name=$1 file=$2 tests=$3 dir="$OUT/$1"
  mkdir -p "$dir"
  rm -rf "$dir/sfwidgets" "$dir/tests"
  rm -rf "$dir/js"
  cp -a "$ROOT/sfwidgets" "$ROOT/tests" "$ROOT/js" "$dir/"  # -a keeps mtimes: mutmut reuses unchanged results
  rm -rf "$dir/tests/browser"
  # no [tool.mutmut] in this copy's pyproject.toml, so mutmut reads setup.cfg
  sed '/^\[tool.mutmut\]/,$d' "$ROOT/pyproject.toml" >"$dir/pyproject.toml"
  {
    echo "[mutmut]"
    echo "source_paths = sfwidgets"
    echo "only_mutate = $file"
    echo "also_copy = js"  # the node tests of test_tug_js.py import js/tug_math.js
    # fork (mutmut's default) starts each mutant from the process that ran the clean tests, with
    # its lru_caches full: code that only builds a cached value never runs. forkserver does not.
    echo "process_isolation = ${MUTATION_ISOLATION:-fork}"
    # wall-clock limit per mutant: TIMEOUT x (the clean time of the tests it runs + 10 s)
    echo "timeout_multiplier = $TIMEOUT"
    echo "timeout_constant = 10"
    printf 'pytest_add_cli_args =\n    -pno:cacheprovider\n    -m\n    not slow\n'  # the long kill/fuzz loops: CI
    for t in $SUBPROCESS_TESTS $STACKLEVEL_TESTS; do printf '    --deselect\n    %s\n' "$t"; done
    echo "pytest_add_cli_args_test_selection ="
    for t in $tests; do echo "    $t"; done
  } >"$dir/setup.cfg"
  echo "== $name ($file): $(date +%H:%M:%S)"
  # set -f: the sample's globs go to mutmut unexpanded
  (set -f; cd "$dir" && env -u PYTHONPATH CI=1 PYTHONHASHSEED=0 nice -n "${MUTATION_NICE:-10}" "$MUTMUT" run --max-children "$CHILDREN" ${MUTATION_SAMPLE:-} \
     >"$dir/run.log" 2>&1) || echo "   mutmut exited with $? (see $dir/run.log)"
  (cd "$dir" && env -u PYTHONPATH "$PY" "$ROOT/tools/mutation_report.py" "$name" "$file") >"$OUT/$name.txt"; head -1 "$OUT/$name.txt"
}

selected=("$@")
for m in "${MODULES[@]}"; do
  IFS='|' read -r name file tests <<<"$m"
  if [ ${#selected[@]} -eq 0 ] || printf '%s\n' "${selected[@]}" | grep -qx "$name"; then
    run_module "$name" "$file" "$tests"
  fi
done
