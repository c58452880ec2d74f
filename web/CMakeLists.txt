# web/: the pages the viewer serves (issue 17). The page's own files and the
# pinned libraries it uses (three.js, uPlot: web/package.json, installed into
# web/node_modules by ci/setup with `npm ci`) are copied into one folder of
# the build tree, build/web/, which is what `director live --view` and
# `director view` serve by default (DIRECTOR_WEB_ROOT; --web-root DIR
# overrides it). The page fetches nothing else.
set(DIRECTOR_WEB_ROOT ${PROJECT_BINARY_DIR}/web CACHE INTERNAL "The built viewer page")

set(page_files index.html viewer.js scene.js plots.js style.css)
# source (under node_modules) -> name under build/web/lib
set(library_files
  three/build/three.module.js three.module.js
  three/build/three.core.js three.core.js
  three/LICENSE three-LICENSE.txt
  uplot/dist/uPlot.esm.js uPlot.esm.js
  uplot/dist/uPlot.min.css uPlot.min.css
  uplot/LICENSE uplot-LICENSE.txt)

set(outputs "")
foreach(f ${page_files})
  add_custom_command(OUTPUT ${DIRECTOR_WEB_ROOT}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${DIRECTOR_WEB_ROOT}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f}
    COMMENT "web: ${f}")
  list(APPEND outputs ${DIRECTOR_WEB_ROOT}/${f})
endforeach()
set(modules ${CMAKE_CURRENT_SOURCE_DIR}/node_modules)
list(LENGTH library_files n)
math(EXPR last "${n} - 1")
foreach(i RANGE 0 ${last} 2)
  math(EXPR j "${i} + 1")
  list(GET library_files ${i} from)
  list(GET library_files ${j} to)
  if(NOT EXISTS ${modules}/${from})
    message(FATAL_ERROR "web/node_modules/${from} is missing: run ci/setup, which installs the "
                        "viewer page's pinned npm packages (web/package-lock.json) with npm ci")
  endif()
  add_custom_command(OUTPUT ${DIRECTOR_WEB_ROOT}/lib/${to}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${modules}/${from} ${DIRECTOR_WEB_ROOT}/lib/${to}
    DEPENDS ${modules}/${from}
    COMMENT "web: lib/${to}")
  list(APPEND outputs ${DIRECTOR_WEB_ROOT}/lib/${to})
endforeach()
add_custom_target(director_web ALL DEPENDS ${outputs})
