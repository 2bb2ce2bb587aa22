# The five stage controllers of the chapter's approach-to-grasp task (§5).
vgrasp_add_plugin(stages SOURCES
  stages_plugin.cpp stage_common.cpp search.cpp approach.cpp coarse_align.cpp precise_align.cpp grasp.cpp)
target_compile_options(stages PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
