# cmake -DMODEL=models/cosmos.xml -DHEADER=cosmos_gaitlib.h -DSTAMP=out -P this file
# Same hash as cosmos::model_hash(): sha256 over the file and every file it includes,
# depth first, each file before its includes, in order of appearance.
function(_concat path depth outvar)
  if(depth GREATER 8 OR NOT EXISTS ${path})
    message(FATAL_ERROR "model hash check: cannot read ${path}")
  endif()
  file(READ ${path} text)
  get_filename_component(dir ${path} DIRECTORY)
  set(all "${text}")
  string(REGEX MATCHALL "<include file=\"[^\"]+\"" incs "${text}")
  foreach(inc ${incs})
    string(REGEX REPLACE "<include file=\"([^\"]+)\"" "\\1" f "${inc}")
    math(EXPR d "${depth} + 1")
    _concat(${dir}/${f} ${d} sub)
    string(APPEND all "${sub}")
  endforeach()
  set(${outvar} "${all}" PARENT_SCOPE)
endfunction()

_concat(${MODEL} 0 all)
string(SHA256 want "${all}")
file(STRINGS ${HEADER} line REGEX "^#define RTC_GAITLIB_MODEL_HASH ")
string(REGEX REPLACE ".*\"([0-9a-f]*)\".*" "\\1" have "${line}")
if(NOT have STREQUAL want)
  message(FATAL_ERROR
    "gaitlib/include/cosmos_gaitlib.h was generated for another model (hash ${have}, "
    "models/cosmos.xml hashes to ${want}). Re-solve the library for this model with the "
    "command on the header's 'Regenerate:' line (gaitlib/README.md), then rebuild.")
endif()
file(WRITE ${STAMP} "${want}\n")
