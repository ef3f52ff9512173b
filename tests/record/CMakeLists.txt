# Tests of lipmwalk_record (label unit).
foreach(name record excitation)
  lipmwalk_add_test(NAME ${name}_test SOURCES ${name}_test.cc LIBS lipmwalk_record)
endforeach()
