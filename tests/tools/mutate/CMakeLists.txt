# SPDX-License-Identifier: MIT
# tools/mutate.sh (docs/testing.md). mutation_list_applies, in every run: each entry of
# tools/mutations.txt still finds its original text in the sources (nothing is built or changed),
# so an edit that moves a mutation's target fails here and the entry is updated with it.
# mutation_score: the mutation run itself (about an hour on 2 cores; label "mutation", outside the
# default run like "soak"): `ctest --test-dir build -L mutation`, or tools/mutate.sh directly.
add_test(NAME mutation_list_applies COMMAND ${PROJECT_SOURCE_DIR}/tools/mutate.sh --check)
set_tests_properties(mutation_list_applies PROPERTIES LABELS "tools;tools/mutate")
add_test(NAME mutation_score
  COMMAND ${PROJECT_SOURCE_DIR}/tools/mutate.sh --build-dir ${PROJECT_BINARY_DIR})
set_tests_properties(mutation_score PROPERTIES LABELS "mutation" TIMEOUT 0 RUN_SERIAL TRUE)
