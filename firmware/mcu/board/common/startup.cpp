// Start-up of the bare-metal image: the vector table, the reset handler (FPU on, .data copied,
// .bss zeroed, the stack painted for the high-water mark, static constructors, main), the fault
// handlers, and the few C library hooks a no-heap, no-exception image needs.
#include <cerrno>
#include <cstddef>
#include <cstdint>

#include "board.hpp"

extern "C" {
// From the linker script.
extern uint32_t __data_load, __data_start, __data_end, __bss_start, __bss_end;
extern uint32_t __stack_bottom, __stack_top;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();

// The application's entry (C++ forbids calling main).
int firmware_main();
void reset_handler();
void fault_handler();
void default_handler();
// The handlers the firmware defines (systick.cpp, main.cpp); the rest fall to default_handler.
void systick_handler();
void link_uart_handler();
void console_uart_handler();
}

namespace {
using Handler = void (*)();
constexpr int kSystemVectors = 16;
struct VectorTable {
  uint32_t* initial_sp;
  Handler system[kSystemVectors - 1];
  Handler irq[hil::mcu::board::kIrqCount];
};

// The board's interrupt lines (board.hpp) routed to the UART handlers, the rest to the default.
constexpr VectorTable make_vectors() {
  namespace board = hil::mcu::board;
  VectorTable v{
      &__stack_top,
      {reset_handler, fault_handler /*NMI*/, fault_handler /*HardFault*/,
       fault_handler /*MemManage*/, fault_handler /*BusFault*/, fault_handler /*UsageFault*/,
       nullptr, nullptr, nullptr, nullptr, default_handler /*SVCall*/, default_handler /*DebugMon*/,
       nullptr, default_handler /*PendSV*/, systick_handler},
      {}};
  for (auto& h : v.irq) h = default_handler;
  const auto route = [&v](const board::UartPort& port, Handler handler) {
    v.irq[port.irq] = handler;
    if (port.second_irq >= 0) v.irq[port.second_irq] = handler;
  };
  route(board::kLinkUart, link_uart_handler);
  route(board::kConsoleUart, console_uart_handler);
  return v;
}
}  // namespace

// The hardware reads it at address 0 (the linker script keeps .vectors first).
__attribute__((section(".vectors"), used)) const VectorTable g_vectors = make_vectors();

// What the stack is painted with: the high-water mark is the lowest word that changed.
extern "C" const uint32_t hil_stack_paint = 0x5AC4C0DEu;

extern "C" void reset_handler() {
#if defined(__ARM_FP)
  // CP10 and CP11 (the FPU) full access before any floating-point instruction.
  hil::mcu::board::reg(hil::mcu::board::kScbCpacr) |= 0xFu << 20;
  asm volatile("dsb\n isb" ::: "memory");
#endif
  for (uint32_t *src = &__data_load, *dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
  for (uint32_t* p = &__bss_start; p < &__bss_end; ++p) *p = 0;
  // Paint the stack below this function's own frame (256 bytes of margin).
  uint32_t* sp = nullptr;
  asm volatile("mov %0, sp" : "=r"(sp));
  for (uint32_t* p = &__stack_bottom; p < sp - 64; ++p) *p = hil_stack_paint;
  for (auto* ctor = __init_array_start; ctor < __init_array_end; ++ctor) (*ctor)();
  firmware_main();
  for (;;) hil::mcu::board::wait_for_interrupt();
}

// A fault is a firmware defect: stop here (a debugger sees where; the rig sees a silent DUT).
extern "C" void fault_handler() {
  for (;;) {
  }
}
extern "C" void default_handler() {
  for (;;) {
  }
}

// The C and C++ runtime hooks. No heap: _sbrk refuses, so a stray malloc returns null instead of
// growing into the stack; the build checks that nothing links malloc (firmware/mcu/tools).
extern "C" void* _sbrk(ptrdiff_t) {
  errno = ENOMEM;
  return reinterpret_cast<void*>(-1);  // NOLINT(performance-no-int-to-ptr)
}
extern "C" void _exit(int) {
  fault_handler();
}
extern "C" int _kill(int, int) {
  return -1;
}
extern "C" int _getpid() {
  return 1;
}
extern "C" void __cxa_pure_virtual() {
  fault_handler();
}
// Virtual destructors name the deleting destructor, which names operator delete; nothing is ever
// deleted (every object is static), so these are never called.
void operator delete(void*) noexcept {
  fault_handler();
}
void operator delete(void*, std::size_t) noexcept {
  fault_handler();
}
