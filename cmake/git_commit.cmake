# Writes OUT, a source that returns the working tree's commit (git describe --always
# --dirty), at every build and only when it changed: a binary names the commit it was
# built from, not the one CMake was configured at.
execute_process(COMMAND git describe --always --dirty WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT commit)
  set(commit "unknown")
endif()
set(text "#include \"socnav/core/version.h\"\n\nnamespace socnav {\n\nconst char* git_commit() { return \"${commit}\"; }\n\n}  // namespace socnav\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUT} "${text}")
endif()
