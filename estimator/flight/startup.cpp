// A Cortex-M's first instructions, for the MPS2 boards QEMU models: the vector table (initial
// stack pointer and reset handler at address 0), zeroing .bss, switching the FPU on, main().
#include <cstdint>

extern "C" {
extern uint32_t __bss_start__, __bss_end__, __stack_top__;
int main();
[[noreturn]] void resetHandler();
}

namespace tunnelsim::flight {
[[noreturn]] void finish(int code);
}

extern "C" void resetHandler() {
  for (uint32_t* p = &__bss_start__; p < &__bss_end__; ++p) *p = 0;
  // CPACR: full access to coprocessors 10 and 11, the FPU, before any floating-point code runs.
  volatile uint32_t* const cpacr = reinterpret_cast<volatile uint32_t*>(0xE000ED88);
  *cpacr |= 0xFu << 20;
  asm volatile("dsb\n\tisb" ::: "memory");
  tunnelsim::flight::finish(main());
}

extern "C" [[noreturn]] void faultHandler() {
  tunnelsim::flight::finish(99);  // a fault: the test sees exit code 99, not a hang
}

__attribute__((section(".vectors"), used)) const void* const kVectors[16] = {
    &__stack_top__,  reinterpret_cast<const void*>(&resetHandler),
    reinterpret_cast<const void*>(&faultHandler), reinterpret_cast<const void*>(&faultHandler),
    reinterpret_cast<const void*>(&faultHandler), reinterpret_cast<const void*>(&faultHandler),
    reinterpret_cast<const void*>(&faultHandler)};

// Flight code allocates nothing; the estimators' virtual destructors still name a deleting
// form, which would pull in free(). Nothing is ever deleted: these are never called.
void operator delete(void*) noexcept {}
void operator delete(void*, unsigned int) noexcept {}
