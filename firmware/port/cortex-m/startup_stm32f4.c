/*
 * Reset and exception vectors for the STM32F405 (Cortex-M4): copy .data
 * from flash, clear .bss, call main.  Every unused vector parks the core in
 * a loop where a debugger finds it; nothing here allocates.
 */
#include <stdint.h>

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;

int main(void);
void Reset_Handler(void);
void Default_Handler(void);
void SysTick_Handler(void);
void HardFault_Handler(void);
/* A transport defines the handlers of its peripheral; the others stay on Default_Handler. */
void CAN1_TX_IRQHandler(void) __attribute__((weak, alias("Default_Handler")));
void CAN1_RX0_IRQHandler(void) __attribute__((weak, alias("Default_Handler")));
void USART1_IRQHandler(void) __attribute__((weak, alias("Default_Handler")));

void Default_Handler(void)
{
    for (;;) {
    }
}

void Reset_Handler(void)
{
    const uint32_t *src = &_sidata;
    for (uint32_t *dst = &_sdata; dst < &_edata; dst++) {
        *dst = *src++;
    }
    for (uint32_t *dst = &_sbss; dst < &_ebss; dst++) {
        *dst = 0u;
    }
    (void)main();
    for (;;) {
    }
}

/* Vectors 0..15 (ARMv7-M) and the STM32F4 interrupts up to USART1 (IRQ 37); the rest are never enabled. */
typedef void (*vector_t)(void);
__attribute__((section(".isr_vector"), used)) static const vector_t vectors[16 + 38] = {
    (vector_t)(uintptr_t)&_estack, /* initial stack pointer */
    Reset_Handler,
    Default_Handler,   /* NMI */
    HardFault_Handler, /* records why and leaves the bus (board_stm32f4.c) */
    Default_Handler,   /* MemManage: disabled, escalates to HardFault */
    Default_Handler,   /* BusFault: likewise */
    Default_Handler,   /* UsageFault: likewise */
    0, 0, 0, 0,        /* reserved */
    Default_Handler,   /* SVCall */
    Default_Handler,   /* DebugMonitor */
    0,                 /* reserved */
    Default_Handler,   /* PendSV */
    SysTick_Handler,
    /* IRQ 0..18: WWDG .. ADC, not enabled */
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,
    CAN1_TX_IRQHandler,  /* IRQ 19 */
    CAN1_RX0_IRQHandler, /* IRQ 20 */
    /* IRQ 21..36: CAN1 RX1 .. I2C2, not enabled */
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    USART1_IRQHandler, /* IRQ 37 */
};
