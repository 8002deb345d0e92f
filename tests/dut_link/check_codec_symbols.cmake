# ctest CodecFreestanding: the codec objects built with freestanding flags reference no heap, no
# exception machinery and no libc I/O. Run as cmake -DNM=... -DOBJECTS="a.o;b.o" -P this-file.
if(NOT NM OR NOT OBJECTS)
  message(FATAL_ERROR "check_codec_symbols: pass -DNM=<nm> and -DOBJECTS=<list of .o>")
endif()
# Anchored names (nm -u prints "U name"): heap, C++ allocation, throw/RTTI, stdio and file I/O.
set(forbidden
  "malloc" "calloc" "realloc" "free" "aligned_alloc" "posix_memalign"
  "_Znwm" "_Znam" "_ZnwmSt11align_val_t" "_ZnamSt11align_val_t" "_ZdlPv.*" "_ZdaPv.*"
  "__cxa_throw" "__cxa_allocate_exception" "__cxa_begin_catch" "__cxa_rethrow" "__gxx_personality_v0"
  "_Unwind_Resume" "_ZTI.*" "_ZSt[0-9]+__throw_.*"
  "printf" "fprintf" "sprintf" "snprintf" "vprintf" "vfprintf" "vsnprintf" "puts" "fputs" "putchar"
  "fwrite" "fread" "fopen" "fclose" "fflush" "write" "read" "open" "close" "__printf_chk"
  "__fprintf_chk" "__snprintf_chk" "__sprintf_chk" "stdout" "stderr")
string(REPLACE ";" "|" alternatives "${forbidden}")
set(bad "")
foreach(obj IN LISTS OBJECTS)
  execute_process(COMMAND ${NM} -u ${obj} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "nm -u ${obj} failed (${rc})")
  endif()
  string(REPLACE "\n" ";" lines "${out}")
  foreach(line IN LISTS lines)
    string(STRIP "${line}" line)
    string(REGEX REPLACE "^U +" "" sym "${line}")
    if(sym MATCHES "^(${alternatives})(@.*)?$")
      get_filename_component(name ${obj} NAME)
      list(APPEND bad "${name}: ${sym}")
    endif()
  endforeach()
endforeach()
list(LENGTH OBJECTS n)
if(bad)
  string(REPLACE ";" "\n  " bad "${bad}")
  message(FATAL_ERROR "the codec must not allocate, throw or do I/O; forbidden symbols:\n  ${bad}")
endif()
message(STATUS "${n} codec objects: no heap, exception or I/O symbols")
