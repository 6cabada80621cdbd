# Writes OUTPUT (fdir/git_commit.h) with the commit of SOURCE_DIR ("-dirty" with local changes,
# "unknown" outside a git checkout); the file is replaced only when the text changes, so only the
# monitor recompiles after a commit. Run at every build by the fdir_git_commit target.
execute_process(COMMAND git -C ${SOURCE_DIR} rev-parse HEAD OUTPUT_VARIABLE commit ERROR_QUIET
                OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE failed)
if(failed OR commit STREQUAL "")
  set(commit "unknown")
else()
  execute_process(COMMAND git -C ${SOURCE_DIR} status --porcelain --untracked-files=no OUTPUT_VARIABLE changes ERROR_QUIET)
  if(NOT changes STREQUAL "")
    set(commit "${commit}-dirty")
  endif()
endif()
set(text "// Generated at build time by monitor/git_commit.cmake: the commit the binaries were built from.\n#pragma once\n\nnamespace fdir {\n\ninline constexpr const char* kGitCommit = \"${commit}\";\n\n}  // namespace fdir\n")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUTPUT} "${text}")
endif()
