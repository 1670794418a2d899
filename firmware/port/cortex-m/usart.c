#include "usart.h"

#include "byte_ring.h"
#include "isr_count.h"
#include "stm32f4_regs.h"

static struct {
    byte_ring_t rx, tx;
    volatile usart_counts_t counts;
} g_usart;

static void irq_mask(void)
{
    NVIC_ICER1 = NVIC_BIT(IRQ_USART1);
    __asm__ volatile("dsb\n\tisb" ::: "memory"); /* masked before the next access, as ARMv7-M asks */
}

static void irq_unmask(void)
{
    NVIC_ISER1 = NVIC_BIT(IRQ_USART1);
}

void usart_init(uint32_t pclk_hz, uint32_t baud)
{
    RCC_AHB1ENR |= RCC_AHB1ENR_GPIOAEN;
    RCC_APB2ENR |= RCC_APB2ENR_USART1EN;
    /* PA9, PA10: alternate function 7 */
    GPIOA_MODER = (GPIOA_MODER & ~(0xFu << 18)) | (GPIO_MODE_AF << 18) | (GPIO_MODE_AF << 20);
    GPIOA_AFRH = (GPIOA_AFRH & ~(0xFFu << 4)) | (GPIO_AF_USART1 << 4) | (GPIO_AF_USART1 << 8);
    /* 16x oversampling: BRR = f_pclk / baud, mantissa and fraction in one (RM0090 30.3.4) */
    USART1_BRR = (pclk_hz + baud / 2u) / baud;
    USART1_CR1 = USART_CR1_UE | USART_CR1_TE | USART_CR1_RE | USART_CR1_RXNEIE;
    irq_unmask();
}

bool usart_read(uint8_t *byte)
{
    return byte_ring_pop(&g_usart.rx, byte);
}

bool usart_rx_waiting(void)
{
    return byte_ring_used(&g_usart.rx) > 0u;
}

bool usart_write(const uint8_t *bytes, uint32_t n)
{
    irq_mask();
    const bool queued = byte_ring_push_all(&g_usart.tx, bytes, n);
    uint8_t next;
    while ((USART1_SR & USART_SR_TXE) != 0u && byte_ring_pop(&g_usart.tx, &next)) {
        USART1_DR = next;
    }
    if (byte_ring_used(&g_usart.tx) > 0u) {
        USART1_CR1 |= USART_CR1_TXEIE;
    }
    irq_unmask();
    if (!queued) {
        isr_count(&g_usart.counts.tx_ring_full);
    }
    return queued;
}

usart_counts_t usart_counts(void)
{
    irq_mask();
    const usart_counts_t copy = {
        .rx_overruns = g_usart.counts.rx_overruns,
        .rx_errors = g_usart.counts.rx_errors,
        .rx_ring_full = g_usart.counts.rx_ring_full,
        .tx_ring_full = g_usart.counts.tx_ring_full,
    };
    irq_unmask();
    return copy;
}

void usart_silence(void)
{
    USART1_CR1 &= ~(USART_CR1_TE | USART_CR1_TXEIE);
}

void USART1_IRQHandler(void)
{
    const uint32_t sr = USART1_SR;
    if ((sr & (USART_SR_RXNE | USART_SR_ORE)) != 0u) {
        const uint8_t byte = (uint8_t)USART1_DR; /* reading SR then DR clears RXNE, ORE, FE, NF, PE */
        if ((sr & USART_SR_ORE) != 0u) {
            isr_count(&g_usart.counts.rx_overruns);
        }
        if ((sr & (USART_SR_FE | USART_SR_NF | USART_SR_PE)) != 0u) {
            isr_count(&g_usart.counts.rx_errors);
        } else if ((sr & USART_SR_RXNE) != 0u && !byte_ring_push(&g_usart.rx, byte)) {
            isr_count(&g_usart.counts.rx_ring_full);
        } else {
            /* queued, or only the overrun's leftover read */
        }
    }
    if ((USART1_CR1 & USART_CR1_TXEIE) != 0u && (sr & USART_SR_TXE) != 0u) {
        uint8_t next;
        if (byte_ring_pop(&g_usart.tx, &next)) {
            USART1_DR = next;
        } else {
            USART1_CR1 &= ~USART_CR1_TXEIE;
        }
    }
}
