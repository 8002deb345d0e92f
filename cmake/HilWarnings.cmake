# Warnings as errors on our own code only (generated C from idlc and third-party headers are exempt).
function(hil_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
      -Wcast-align -Woverloaded-virtual -Wdouble-promotion -Wformat=2 -Werror>)
endfunction()
