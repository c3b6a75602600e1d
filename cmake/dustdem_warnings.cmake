# dustdem_target_options(<target>): the warning, sanitizer and architecture flags every
# dustdem target gets. Third-party headers are included as SYSTEM so -Werror is ours only.
function(dustdem_target_options target)
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
    if(DUSTDEM_WERROR)
        target_compile_options(${target} PRIVATE -Werror)
    endif()
    if(DUSTDEM_SANITIZE)
        target_compile_options(${target} PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer)
        target_link_options(${target} PUBLIC -fsanitize=address,undefined)
    endif()
    # No fused multiply-add contraction: a -march=native build (which has FMA) then rounds
    # every operation as the portable build does, so both give bitwise the same results.
    # sqrt sets no errno and floating-point exceptions are not trapped, which lets the contact
    # loops use vector square roots and compute both sides of a mask (engine/contact/
    # contact_block.cpp). Neither changes a value: a negative argument's root is NaN either
    # way, and dustdem never enables FP traps.
    target_compile_options(${target} PRIVATE -ffp-contract=off -fno-math-errno -fno-trapping-math)
    if(DUSTDEM_NATIVE)
        target_compile_options(${target} PUBLIC -march=native)
    endif()
endfunction()
