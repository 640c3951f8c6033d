# gnclab compare: doctest for the pure parts, end-to-end ctest for the command.
# Controllers that segfault, hang or return NaN, in their own folder: no other test sees them.
gnc_label_tests(quick)
set(fixtures "${CMAKE_CURRENT_BINARY_DIR}/fixtures")
gnc_add_plugin(compare_misbehaving SOURCES fixtures/misbehaving.cpp OUTPUT_DIRECTORY "${fixtures}")
# Written against the C ABI without gnclab/plugin.hpp, so its exceptions reach the host.
add_library(compare_throwing MODULE fixtures/throwing.cpp)
target_link_libraries(compare_throwing PRIVATE gnclab::plugin_api)
set_target_properties(compare_throwing PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY "${fixtures}"
  CXX_VISIBILITY_PRESET hidden)
gnc_index_plugin(compare_throwing)

gnc_add_test(test_compare
  SOURCES merge_test.cpp monte_carlo_test.cpp plan_test.cpp isolated_test.cpp summary_test.cpp
  LIBS gnclab_compare)
add_dependencies(test_compare gnc_guidance gnc_controllers gnc_estimators)
target_compile_definitions(test_compare PRIVATE
  GNCLAB_BUILTIN_PLUGIN_DIR="${GNCLAB_BUILTIN_PLUGIN_DIR}" GNCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# End-to-end cases of cli_test.py, each with an output folder of its own.
foreach(case identical_seeds_give_identical_metrics metrics_independent_of_jobs_and_other_variants
    file_variants_and_seed_list isolates_segfault_hang_and_nan interrupted_compare_summarises_what_flew
    shipped_scenarios_run run_flies_one_compare_run_alone no_log_writes_metrics_only
    resume_flies_only_what_is_missing run_names_the_plugin_that_crashed_hung_or_threw
    plugin_messages_are_kept_and_bounded one_compare_per_folder own_reports_for_traced_and_first_failed_runs
    keep_logs_of_failed_runs_only shards_merge_into_the_unsharded_outputs)
  add_test(NAME compare.${case} COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/cli_test.py" ${case}
           WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  set_tests_properties(compare.${case} PROPERTIES ENVIRONMENT
    "GNC_PLUGIN_PATH=${fixtures}:${CMAKE_BINARY_DIR}/tests/host/fixtures/faulty;GNCLAB=$<TARGET_FILE:gnclab>;OUT=${CMAKE_CURRENT_BINARY_DIR}/out/${case}")
endforeach()

# The README's GNU parallel recipe, on this one host.
add_test(NAME compare.parallel_recipe COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/parallel_recipe.sh"
  $<TARGET_FILE:gnclab> "${CMAKE_CURRENT_BINARY_DIR}/out/parallel_recipe" WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
set_tests_properties(compare.parallel_recipe PROPERTIES ENVIRONMENT "GNC_PLUGIN_PATH=")

# Bad input: one clear line on stderr and the exit code.
set(expect "${PROJECT_SOURCE_DIR}/tests/cli/expect_error.sh")
function(compare_error name code regex)
  cmake_parse_arguments(PARSE_ARGV 3 arg "" "" "COMMAND")
  add_test(NAME compare.${name} COMMAND "${expect}" ${code} "${regex}" -- $<TARGET_FILE:gnclab> compare ${arg_COMMAND}
           WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  set_tests_properties(compare.${name} PROPERTIES ENVIRONMENT "GNC_PLUGIN_PATH=")
endfunction()
set(s "tests/compare/scenarios")
set(o "${CMAKE_CURRENT_BINARY_DIR}/out/errors")
compare_error(variant_unknown_key 1 "variant 'heavy': .*unknown_key\\.toml:14:1: vehicle\\.mas_kg: unknown key.*did you mean 'mass_kg'"
  COMMAND ${s}/unknown_key.toml -o ${o})
compare_error(zero_seeds_in_scenario 1 "zero_seeds\\.toml:[0-9]+:[0-9]+: monte_carlo\\.seeds: zero seeds"
  COMMAND ${s}/zero_seeds.toml -o ${o})
compare_error(zero_seeds_option 2 "^gnclab compare: --seeds: Value 0 not in range 1 to 1000000" COMMAND ${s}/identical.toml --seeds 0 -o ${o})
compare_error(output_folder_not_writable 1 "cannot create the output folder '/proc/gnclab_cannot_write_here"
  COMMAND ${s}/identical.toml -o /proc/gnclab_cannot_write_here)
compare_error(duplicate_variant_names 1 "two variants are named 'a'" COMMAND ${s}/identical.toml ${s}/identical.toml -o ${o})
compare_error(missing_scenario 2 "gnclab compare: missing SCENARIO" COMMAND -o ${o})
compare_error(timeout_not_a_number 2 "^gnclab compare: --timeout: " COMMAND ${s}/identical.toml --timeout soon -o ${o})
compare_error(keep_logs_unknown 2 "^gnclab compare: --keep-logs: " COMMAND ${s}/identical.toml --keep-logs some -o ${o})
compare_error(keep_logs_and_no_log 2 "^gnclab compare: --no-log excludes --keep-logs" COMMAND ${s}/identical.toml --keep-logs failed --no-log -o ${o})
compare_error(unknown_option 2 "unknown option '--fast'" COMMAND ${s}/identical.toml --fast)
add_test(NAME compare.help COMMAND gnclab compare --help)
set_tests_properties(compare.help PROPERTIES PASS_REGULAR_EXPRESSION "usage: gnclab compare")

# --slurm: the job array and the merge job, printed with --dry-run; without sbatch, an error.
add_test(NAME compare.slurm_dry_run COMMAND $<TARGET_FILE:gnclab> compare tests/compare/scenarios/identical.toml
  --seeds 4 --slurm --shards 2 --partition short --time 00:10:00 --dry-run -o "${CMAKE_CURRENT_BINARY_DIR}/out/slurm")
set_tests_properties(compare.slurm_dry_run PROPERTIES WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
  PASS_REGULAR_EXPRESSION "#SBATCH --partition=short\n#SBATCH --time=00:10:00\n#SBATCH --array=1-2\n.*compare tests/compare/scenarios/identical\\.toml --seeds 4 --jobs [0-9]+ --resume --shard \"\\$SLURM_ARRAY_TASK_ID/2\" -o [^ ]*/out/slurm/shards/\"\\$SLURM_ARRAY_TASK_ID\".*compare merge [^ ]*/out/slurm [^ ]*/out/slurm/shards/1 [^ ]*/out/slurm/shards/2")
compare_error(slurm_without_sbatch 1 "'sbatch' is not on PATH: --slurm submits to Slurm from a machine that has it"
  COMMAND tests/compare/scenarios/identical.toml --slurm -o ${CMAKE_CURRENT_BINARY_DIR}/out/slurm_none)
# A PATH with the tools expect_error.sh uses and no sbatch, whatever the machine has installed.
set(no_sbatch "${CMAKE_CURRENT_BINARY_DIR}/path_without_sbatch")
file(MAKE_DIRECTORY "${no_sbatch}")
foreach(tool bash env mktemp wc cat rm grep)
  find_program(tool_${tool} ${tool} REQUIRED)
  file(CREATE_LINK "${tool_${tool}}" "${no_sbatch}/${tool}" SYMBOLIC)
endforeach()
set_tests_properties(compare.slurm_without_sbatch PROPERTIES ENVIRONMENT "GNC_PLUGIN_PATH=;PATH=${no_sbatch}")

# compare --slurm against a real one-node Slurm the script sets up (SKIP, exit 77, where Slurm
# cannot start here); one at a time: its daemons take fixed ports.
add_test(NAME compare.slurm_cluster COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster.sh"
  $<TARGET_FILE:gnclab> "${CMAKE_CURRENT_BINARY_DIR}/out/slurm_cluster" WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
set_tests_properties(compare.slurm_cluster PROPERTIES ENVIRONMENT "GNC_PLUGIN_PATH=" SKIP_RETURN_CODE 77
  RESOURCE_LOCK slurm_ports TIMEOUT 300)

# --jobs defaults to a Slurm task's CPUs under Slurm.
add_test(NAME compare.jobs_from_slurm_cpus_per_task COMMAND $<TARGET_FILE:gnclab> compare
  tests/compare/scenarios/identical.toml --seeds 1 -o "${CMAKE_CURRENT_BINARY_DIR}/out/slurm_cpus")
set_tests_properties(compare.jobs_from_slurm_cpus_per_task PROPERTIES WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
  ENVIRONMENT "GNC_PLUGIN_PATH=;SLURM_CPUS_PER_TASK=3" PASS_REGULAR_EXPRESSION "2 runs, 3 at a time")
