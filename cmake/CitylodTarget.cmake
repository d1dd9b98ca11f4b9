# citylod_target(<target>): the one place where citylod's own targets get their language standard,
# warnings and sanitizer flags. Third-party code never goes through here, so -Werror only hits our code.
function(citylod_target target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
    -Woverloaded-virtual -Wimplicit-fallthrough -Wno-missing-field-initializers
    # GCC 12 reports -Wrestrict false positives inside std::string concatenation (GCC PR 105329).
    $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
    # GCC 12 at -O3 reports -Wmaybe-uninitialized false positives inside libstdc++ containers of
    # temporaries (e.g. PR 105562), so the check is off for GCC.
    $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  if(CITYLOD_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(CITYLOD_SANITIZE)
    # -fno-sanitize=vptr: CGAL's Arrangement_2 iterators downcast face/halfedge base objects to the
    # extended types by static_cast, which UBSan's vptr check reports inside CGAL headers on every use.
    target_compile_options(${target} PUBLIC -fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                                            -fno-sanitize-recover=undefined)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
endfunction()
