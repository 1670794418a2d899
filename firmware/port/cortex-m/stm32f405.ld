/* STM32F405RG: 1 MiB flash at 0x08000000, 128 KiB SRAM at 0x20000000.
 * The stack grows down from the top of SRAM; the build checks its depth
 * (-fcallgraph-info) against FW_STACK_BUDGET, and data + bss against RAM. */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}
ENTRY(Reset_Handler)
_estack = ORIGIN(RAM) + LENGTH(RAM);

SECTIONS
{
    .isr_vector : { KEEP(*(.isr_vector)) } > FLASH
    .text : { *(.text*) *(.rodata*) . = ALIGN(4); } > FLASH
    .ARM.exidx : { *(.ARM.exidx*) } > FLASH
    _sidata = LOADADDR(.data);
    .data : { _sdata = .; *(.data*) . = ALIGN(4); _edata = .; } > RAM AT > FLASH
    .bss (NOLOAD) : { _sbss = .; *(.bss*) *(COMMON) . = ALIGN(4); _ebss = .; } > RAM
    /* kept across a reset (not zeroed): the HardFault record for the next boot */
    .noinit (NOLOAD) : { *(.noinit*) . = ALIGN(4); } > RAM
    /* the provisioning record (board_keys.c): the last sector's first 32 bytes, erased in every build */
    .sf_provision 0x080E0000 : { KEEP(*(.sf_provision)) } > FLASH
    /DISCARD/ : { *(.ARM.attributes) *(.comment) }
}
