# Fails when the simulator's code (core/src/sim) calls a KinFrame function outside its own
# namespace other than the readers/writers, the model and movement loaders and the error type:
# the ground truth must not be computed with the frame, Euler, axis or event functions that the
# end-to-end tests judge (SIMULATOR.md, Ground truth). Reads the symbols of the compiled objects,
# so a call through an out-of-line header function counts as much as a call into another file.
# Inline header code leaves no symbol once inlined: the sources may also include only these.
file(GLOB sources "${SIM_DIR}/*.cpp" "${SIM_DIR}/*.h")
foreach(f IN LISTS sources)
  file(STRINGS "${f}" includes REGEX "^#include \"kinframe/")
  foreach(i IN LISTS includes)
    if(NOT i MATCHES "\"kinframe/(io/[a-z_]+|model/body_model|model/movements|sim/[a-z_]+|util/[a-z_]+)\\.h\"")
      message(FATAL_ERROR "${f}: the simulator must not include ${i}")
    endif()
  endforeach()
endforeach()

execute_process(COMMAND "${NM}" -C "${CORE_LIB}" OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nm failed on ${CORE_LIB}")
endif()
string(REPLACE "\n" ";" lines "${out}")
set(member "")
set(seen "")
set(bad "")
foreach(l IN LISTS lines)
  if(l MATCHES "^([A-Za-z0-9_]+)\\.cpp\\.o:$")
    set(member "${CMAKE_MATCH_1}")
    continue()
  endif()
  if(NOT member MATCHES "^(body|truth|simulator|trackers)$")
    continue()
  endif()
  list(APPEND seen "${member}")
  if(NOT l MATCHES "^[ 0-9a-f]* [UTWtVv] (.*kinframe::.*)$")
    continue()
  endif()
  set(sym "${CMAKE_MATCH_1}")
  # Names of what a symbol belongs to: strip template arguments and parameter lists.
  set(name "${sym}")
  foreach(i RANGE 8)
    string(REGEX REPLACE "<[^<>]*>" "" name "${name}")
  endforeach()
  string(REGEX REPLACE "\\(.*$" "" name "${name}")
  string(REGEX REPLACE "^.* " "" name "${name}") # a template function's return type
  if(name MATCHES "^(typeinfo|vtable|guard variable|non-virtual thunk)")
    continue()
  endif()
  if(NOT name MATCHES "kinframe::")
    continue() # a std:: or Eigen function instantiated on a KinFrame type
  endif()
  if(name MATCHES "^kinframe::sim::"
     OR name MATCHES "^kinframe::util::(writeFileAtomically|AtomicFileWriter)"
     OR name MATCHES "^kinframe::io::(write[A-Za-z]+|saveSession|getKinectJointNames|Recording|Session|SubjectRef|TrialRef|findSkeleton|getSkeletons|Skeleton)"
     OR name MATCHES "^kinframe::(loadBodyModel|loadMovements|findMovement|getDefault[A-Za-z]+|makeError|Error|Result|BodyModel::find[A-Za-z]+|BodyModel|MovementDef|JointDef|ClusterDef|SegmentDef)"
     OR name MATCHES "^(std|Eigen|nlohmann|__gnu_cxx)::")
    continue()
  endif()
  list(APPEND bad "${member}.cpp: ${sym}")
endforeach()
list(REMOVE_DUPLICATES seen)
list(LENGTH seen n)
if(NOT n EQUAL 4)
  message(FATAL_ERROR "expected the objects body, truth, simulator and trackers in ${CORE_LIB}, found: ${seen}")
endif()
if(bad)
  list(REMOVE_DUPLICATES bad)
  string(REPLACE ";" "\n" bad "${bad}")
  message(FATAL_ERROR "the simulator uses KinFrame code that the tests judge:\n${bad}")
endif()
message(STATUS "the simulator's objects (${seen}) use none of the judged KinFrame functions")
