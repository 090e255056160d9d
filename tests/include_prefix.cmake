# Fails when a source file includes an installed layer's header without the
# ciscal/ prefix ("core/x.h" instead of "ciscal/core/x.h"): such an include
# only works in the tree, through the source root on the include path.
# Arguments: -DSOURCE_DIR=<ciscal source root>
set(unprefixed "")
foreach(folder core sim solvers pa1 pa2 live apps bench tests fuzz)
  file(GLOB_RECURSE files "${SOURCE_DIR}/${folder}/*.h"
       "${SOURCE_DIR}/${folder}/*.cc")
  foreach(file ${files})
    file(STRINGS "${file}" lines
         REGEX "^#include \"(core|sim|solvers|pa1|pa2|live)/")
    foreach(line ${lines})
      string(APPEND unprefixed "\n  ${file}: ${line}")
    endforeach()
  endforeach()
endforeach()
if(unprefixed)
  message(FATAL_ERROR "include these as \"ciscal/...\":${unprefixed}")
endif()
