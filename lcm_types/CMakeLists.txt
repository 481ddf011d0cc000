# LCM message types, generated at build time by lcm-gen (never committed) for
# C (cosmos_lcm_c), C++ (cosmos_lcm_cpp), Java (cosmos_lcm_types.jar, for lcm-spy)
# and Python (build/lcm_types/python).
file(GLOB COSMOS_LCM_FILES ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
set(gen ${CMAKE_CURRENT_BINARY_DIR})
set(c_srcs "")
set(c_hdrs "")
set(cpp_hdrs "")
set(py_srcs "")
set(java_srcs "")
foreach(f ${COSMOS_LCM_FILES})
  get_filename_component(n ${f} NAME_WE)
  list(APPEND c_srcs ${gen}/c/cosmos_${n}.c)
  list(APPEND c_hdrs ${gen}/c/cosmos_${n}.h)
  list(APPEND cpp_hdrs ${gen}/cpp/cosmos/${n}.hpp)
  list(APPEND py_srcs ${gen}/python/cosmos/${n}.py)
  list(APPEND java_srcs ${gen}/java/cosmos/${n}.java)
endforeach()

add_custom_command(
  OUTPUT ${c_srcs} ${c_hdrs} ${cpp_hdrs} ${py_srcs} ${java_srcs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}/c ${gen}/cpp ${gen}/python ${gen}/java
  COMMAND ${LCM_GEN} --lazy -c --c-cpath ${gen}/c --c-hpath ${gen}/c ${COSMOS_LCM_FILES}
  COMMAND ${LCM_GEN} --lazy -x --cpp-hpath ${gen}/cpp ${COSMOS_LCM_FILES}
  COMMAND ${LCM_GEN} --lazy -p --ppath ${gen}/python ${COSMOS_LCM_FILES}
  COMMAND ${LCM_GEN} --lazy -j --jpath ${gen}/java ${COSMOS_LCM_FILES}
  DEPENDS ${COSMOS_LCM_FILES}
  COMMENT "lcm-gen: cosmos message types (C, C++, Python, Java)")

add_library(cosmos_lcm_c STATIC ${c_srcs})
target_include_directories(cosmos_lcm_c PUBLIC $<BUILD_INTERFACE:${gen}/c> $<INSTALL_INTERFACE:include/cosmos>)
target_link_libraries(cosmos_lcm_c PUBLIC cosmos_lcm)
set_target_properties(cosmos_lcm_c PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_custom_target(cosmos_lcm_cpp_gen DEPENDS ${cpp_hdrs} ${py_srcs})
add_library(cosmos_lcm_cpp INTERFACE)
add_dependencies(cosmos_lcm_cpp cosmos_lcm_cpp_gen)
target_include_directories(cosmos_lcm_cpp INTERFACE ${gen}/cpp)
target_link_libraries(cosmos_lcm_cpp INTERFACE cosmos_lcm)

# Java classes in a jar, so lcm-spy decodes every type with it on its CLASSPATH.
set(COSMOS_LCM_JAR ${gen}/cosmos_lcm_types.jar CACHE INTERNAL "")
add_custom_command(
  OUTPUT ${COSMOS_LCM_JAR}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}/java_classes
  COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR} -d ${gen}/java_classes ${java_srcs}
  COMMAND ${Java_JAR_EXECUTABLE} cf ${COSMOS_LCM_JAR} -C ${gen}/java_classes .
  DEPENDS ${java_srcs}
  COMMENT "javac + jar: cosmos_lcm_types.jar for lcm-spy")
add_custom_target(cosmos_lcm_jar ALL DEPENDS ${COSMOS_LCM_JAR})

set(COSMOS_LCM_PYTHON_DIR ${gen}/python CACHE INTERNAL "")
