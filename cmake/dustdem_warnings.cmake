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
    # No fused multiply-add contraction: the AVX-512 and AVX2 compilations of the contact
    # loops in the portable build (engine/contact/contact_block.cpp) round every operation as
    # the baseline one does, so all give bitwise the same results. (A -march=native build
    # still differs from the portable one in the last bits: measured, cause not yet found.)
    # sqrt sets no errno and floating-point exceptions are not trapped, which lets the contact
    # loops use vector square roots and compute both sides of a mask (engine/contact/
    # contact_block.cpp). Neither changes a value: a negative argument's root is NaN either
    # way, and dustdem never enables FP traps.
    target_compile_options(${target} PRIVATE -ffp-contract=off -fno-math-errno -fno-trapping-math)
    if(DUSTDEM_NATIVE)
        target_compile_options(${target} PUBLIC -march=native)
    endif()
endfunction()
