// The default catalog (data/hipparcos_v8_j2000.csv), linked into the library.
    .section .rodata
    .global starsim_embedded_catalog_begin
    .global starsim_embedded_catalog_end
    .balign 16
starsim_embedded_catalog_begin:
    .incbin STARSIM_CATALOG_PATH
starsim_embedded_catalog_end:
    .byte 0
    .section .note.GNU-stack,"",@progbits
