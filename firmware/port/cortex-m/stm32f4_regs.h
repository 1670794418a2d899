/*
 * stm32f4_regs - the few STM32F405 registers this port touches (RM0090),
 * as fixed addresses.  Written out here instead of the vendor's CMSIS
 * device header, which Debian does not package.
 */
#ifndef STM32F4_REGS_H
#define STM32F4_REGS_H

#include <stdint.h>

#define STM32_REG(addr) (*(volatile uint32_t *)(uintptr_t)(addr))

/* RCC (RM0090 section 7.3) */
#define RCC_BASE 0x40023800u
#define RCC_CR STM32_REG(RCC_BASE + 0x00u)
#define RCC_PLLCFGR STM32_REG(RCC_BASE + 0x04u)
#define RCC_CFGR STM32_REG(RCC_BASE + 0x08u)
#define RCC_AHB1ENR STM32_REG(RCC_BASE + 0x30u)
#define RCC_APB1ENR STM32_REG(RCC_BASE + 0x40u)
#define RCC_APB2ENR STM32_REG(RCC_BASE + 0x44u)
#define RCC_CSR STM32_REG(RCC_BASE + 0x74u)
#define RCC_CR_HSIRDY (1u << 1)
#define RCC_CR_HSEON (1u << 16)
#define RCC_CR_HSERDY (1u << 17)
#define RCC_CR_PLLON (1u << 24)
#define RCC_CR_PLLRDY (1u << 25)
#define RCC_PLLCFGR_SRC_HSE (1u << 22)
#define RCC_CFGR_SW_PLL 2u
#define RCC_CFGR_SWS_MASK (3u << 2)
#define RCC_CFGR_SWS_PLL (2u << 2)
#define RCC_CFGR_PPRE1_DIV4 (5u << 10)
#define RCC_CFGR_PPRE2_DIV2 (4u << 13)
#define RCC_CSR_LSION 1u
#define RCC_CSR_IWDGRSTF (1u << 29)
#define RCC_CSR_RMVF (1u << 24)
#define RCC_AHB1ENR_GPIOAEN (1u << 0)
#define RCC_APB1ENR_CAN1EN (1u << 25)
#define RCC_APB2ENR_USART1EN (1u << 4)

/* Flash interface (section 3.9): wait states for the core clock */
#define FLASH_ACR STM32_REG(0x40023C00u)
#define FLASH_ACR_LATENCY_4WS 4u
#define FLASH_ACR_PRFTEN (1u << 8)
#define FLASH_ACR_ICEN (1u << 9)
#define FLASH_ACR_DCEN (1u << 10)

/* Independent watchdog (section 19.4), clocked by the 32 kHz LSI */
#define IWDG_KR STM32_REG(0x40003000u)
#define IWDG_PR STM32_REG(0x40003004u)
#define IWDG_RLR STM32_REG(0x40003008u)
#define IWDG_KEY_UNLOCK 0x5555u
#define IWDG_KEY_FEED 0xAAAAu
#define IWDG_KEY_START 0xCCCCu

/* GPIOA (section 8.4): PA11 = CAN1_RX, PA12 = CAN1_TX, alternate function 9 */
#define GPIOA_BASE 0x40020000u
#define GPIOA_MODER STM32_REG(GPIOA_BASE + 0x00u)
#define GPIOA_OSPEEDR STM32_REG(GPIOA_BASE + 0x08u)
#define GPIOA_AFRH STM32_REG(GPIOA_BASE + 0x24u)
#define GPIO_MODE_AF 2u
#define GPIO_AF_CAN1 9u
/* PA9 = USART1_TX, PA10 = USART1_RX, alternate function 7 */
#define GPIO_AF_USART1 7u

/* bxCAN (section 32.9) */
#define CAN1_BASE 0x40006400u
#define CAN_MCR STM32_REG(CAN1_BASE + 0x000u)
#define CAN_MSR STM32_REG(CAN1_BASE + 0x004u)
#define CAN_TSR STM32_REG(CAN1_BASE + 0x008u)
#define CAN_RF0R STM32_REG(CAN1_BASE + 0x00Cu)
#define CAN_IER STM32_REG(CAN1_BASE + 0x014u)
#define CAN_ESR STM32_REG(CAN1_BASE + 0x018u)
#define CAN_BTR STM32_REG(CAN1_BASE + 0x01Cu)
#define CAN_TIR(n) STM32_REG(CAN1_BASE + 0x180u + 0x10u * (n))
#define CAN_TDTR(n) STM32_REG(CAN1_BASE + 0x184u + 0x10u * (n))
#define CAN_TDLR(n) STM32_REG(CAN1_BASE + 0x188u + 0x10u * (n))
#define CAN_TDHR(n) STM32_REG(CAN1_BASE + 0x18Cu + 0x10u * (n))
#define CAN_RI0R STM32_REG(CAN1_BASE + 0x1B0u)
#define CAN_RDT0R STM32_REG(CAN1_BASE + 0x1B4u)
#define CAN_RDL0R STM32_REG(CAN1_BASE + 0x1B8u)
#define CAN_RDH0R STM32_REG(CAN1_BASE + 0x1BCu)
#define CAN_FMR STM32_REG(CAN1_BASE + 0x200u)
#define CAN_FM1R STM32_REG(CAN1_BASE + 0x204u)
#define CAN_FS1R STM32_REG(CAN1_BASE + 0x20Cu)
#define CAN_FFA1R STM32_REG(CAN1_BASE + 0x214u)
#define CAN_FA1R STM32_REG(CAN1_BASE + 0x21Cu)
#define CAN_F0R1 STM32_REG(CAN1_BASE + 0x240u)
#define CAN_F0R2 STM32_REG(CAN1_BASE + 0x244u)

#define CAN_MCR_INRQ (1u << 0)
#define CAN_MCR_SLEEP (1u << 1)
#define CAN_MCR_TXFP (1u << 2)
#define CAN_MCR_ABOM (1u << 6)
#define CAN_MSR_INAK (1u << 0)
#define CAN_TSR_TME_SHIFT 26u
#define CAN_TSR_RQCP_ALL ((1u << 0) | (1u << 8) | (1u << 16))
#define CAN_IER_TMEIE (1u << 0)
#define CAN_IER_FMPIE0 (1u << 1)
#define CAN_IER_FOVIE0 (1u << 3)
#define CAN_RF0R_FMP0 3u
#define CAN_RF0R_FOVR0 (1u << 4)
#define CAN_RF0R_RFOM0 (1u << 5)
#define CAN_TIR_TXRQ (1u << 0)
#define CAN_RIR_IDE (1u << 2)
#define CAN_RIR_RTR (1u << 1)
#define CAN_ID_SHIFT 21u
#define CAN_FMR_FINIT (1u << 0)

/* USART1 (section 30.6), on APB2 */
#define USART1_BASE 0x40011000u
#define USART1_SR STM32_REG(USART1_BASE + 0x00u)
#define USART1_DR STM32_REG(USART1_BASE + 0x04u)
#define USART1_BRR STM32_REG(USART1_BASE + 0x08u)
#define USART1_CR1 STM32_REG(USART1_BASE + 0x0Cu)
#define USART_SR_PE (1u << 0)
#define USART_SR_FE (1u << 1)
#define USART_SR_NF (1u << 2)
#define USART_SR_ORE (1u << 3)
#define USART_SR_RXNE (1u << 5)
#define USART_SR_TXE (1u << 7)
#define USART_CR1_RE (1u << 2)
#define USART_CR1_TE (1u << 3)
#define USART_CR1_RXNEIE (1u << 5)
#define USART_CR1_TXEIE (1u << 7)
#define USART_CR1_UE (1u << 13)

/* Cortex-M4 system control block and NVIC (ARMv7-M ARM B3.2, B3.4); CAN1 TX is IRQ 19, RX0 is 20, USART1 37 */
#define SCB_ICSR STM32_REG(0xE000ED04u)
#define SCB_ICSR_PENDSTSET (1u << 26)
#define SCB_CFSR STM32_REG(0xE000ED28u)
#define SCB_HFSR STM32_REG(0xE000ED2Cu)
#define NVIC_ISER0 STM32_REG(0xE000E100u)
#define NVIC_ICER0 STM32_REG(0xE000E180u)
#define NVIC_ISER1 STM32_REG(0xE000E104u)
#define NVIC_ICER1 STM32_REG(0xE000E184u)
#define NVIC_BIT(irq) (1u << ((irq) & 31u))
#define IRQ_CAN1_TX 19u
#define IRQ_CAN1_RX0 20u
#define IRQ_USART1 37u

/* Cortex-M4 SysTick (ARMv7-M ARM B3.3) */
#define SYST_CSR STM32_REG(0xE000E010u)
#define SYST_RVR STM32_REG(0xE000E014u)
#define SYST_CVR STM32_REG(0xE000E018u)
#define SYST_CSR_ENABLE_TICKINT_CORE 7u

#endif
