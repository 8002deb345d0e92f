# Warnings as errors on our own code only (generated C from idlc and third-party headers are exempt).
function(hil_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
      -Wcast-align -Woverloaded-virtual -Wdouble-promotion -Wformat=2 -Werror>)
  # With -fsanitize, GCC 12's flow analysis reports maybe-uninitialized inside libstdc++ headers
  # (<regex>'s std::function state) that the plain build does not: keep it a warning there, the
  # plain build still makes it an error.
  if(HIL_SANITIZE)
    target_compile_options(${target} PRIVATE
      $<$<COMPILE_LANGUAGE:CXX>:-Wno-error=maybe-uninitialized>)
  endif()
endfunction()
