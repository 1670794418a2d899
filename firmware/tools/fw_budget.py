#!/usr/bin/python3
"""fw_budget - check a firmware image against its flash, RAM and stack budgets.

usage: fw_budget.py ELF SIZE_TOOL OBJDUMP FLASH_MAX RAM_MAX STACK_MAX CI_FILE...

Flash is every allocated section loaded from flash (text, rodata, vectors,
the .data image); RAM is .data + .bss + .noinit (the stack is not in them: it grows
down from the top of SRAM).  The worst-case stack is the deepest call path
from Reset_Handler in GCC's -fcallgraph-info=su graphs, plus the deepest
interrupt handler path stacked on top of it and the HardFault handler on
top of that (each with the 32-byte exception frame the core pushes).  A function with dynamic stack use, a cycle
(recursion) or an indirect call makes the check fail: the bound would not be
a bound.  Library functions without a graph (libgcc's 64-bit division,
newlib's memset and memcpy) are measured from the image's disassembly:
their register pushes, stack adjustments and the library functions they
call in turn.
"""
import re
import subprocess
import sys

EXCEPTION_FRAME_BYTES = 32
# Interrupts share one priority (no nesting among them); HardFault can preempt any of them.
# A transport's handlers that the image does not define are aliases of Default_Handler (startup_stm32f4.c).
HANDLERS = ("SysTick_Handler", "Default_Handler", "CAN1_TX_IRQHandler", "CAN1_RX0_IRQHandler", "USART1_IRQHandler")
FAULT_HANDLERS = ("HardFault_Handler",)


def sections(size_tool, elf):
    out = subprocess.run([size_tool, "-A", "-d", elf], check=True, capture_output=True, text=True).stdout
    sizes = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[1].isdigit():
            sizes[parts[0]] = int(parts[1])
    return sizes


def call_graph(ci_files):
    frames, edges, problems = {}, {}, []
    node = re.compile(r'node: \{ title: "([^"]+)" label: "[^"]*\\n(\d+) bytes \(([^)]+)\)"')
    edge = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
    for path in ci_files:
        with open(path) as f:
            for line in f:
                m = node.search(line)
                if m:
                    name, size, kind = m.group(1), int(m.group(2)), m.group(3)
                    frames[name] = size
                    if kind != "static":
                        problems.append(f"{name}: {kind} stack use")
                    continue
                m = edge.search(line)
                if m:
                    if m.group(2) == "__indirect_call":
                        problems.append(f"{m.group(1)}: an indirect call")
                    edges.setdefault(m.group(1), set()).add(m.group(2))
    return frames, edges, problems


def library_graph(objdump, elf):
    """Frame sizes and calls of every function in the image, from its disassembly."""
    out = subprocess.run([objdump, "-d", elf], check=True, capture_output=True, text=True).stdout
    frames, edges, current = {}, {}, None
    head = re.compile(r"^[0-9a-f]+ <([^>]+)>:$")
    for line in out.splitlines():
        m = head.match(line)
        if m:
            current = m.group(1)
            frames[current] = 0
            continue
        if current is None or "\t" not in line:
            continue
        text = line.split("\t", 2)[-1]
        m = re.match(r"(push|stmdb\s+sp!,)\s*\{([^}]*)\}", text)
        if m:
            frames[current] += 4 * len(m.group(2).split(","))
        m = re.match(r"sub(?:\.w)?\s+sp, #(\d+)", text)
        if m:
            frames[current] += int(m.group(1))
        m = re.search(r"\[sp, #-(\d+)\]!", text)
        if m:
            frames[current] += int(m.group(1))
        m = re.match(r"bl\s+[0-9a-f]+ <([^>+]+)>", text)
        if m:
            edges.setdefault(current, set()).add(m.group(1))
    return frames, edges


def deepest(name, frames, edges, path, library, lib_frames, lib_edges):
    if name in path:
        raise ValueError("recursion: " + " -> ".join(path + [name]))
    if name not in frames:
        if name not in lib_frames:
            raise ValueError(f"{name}: called but not in the image")
        library.add(name)
        best, best_path = 0, []
        for callee in sorted(lib_edges.get(name, ())):
            depth, sub = deepest(callee, {}, {}, path + [name], library, lib_frames, lib_edges)
            if depth > best:
                best, best_path = depth, sub
        return lib_frames[name] + best, [name] + best_path
    best, best_path = 0, []
    for callee in sorted(edges.get(name, ())):
        depth, sub = deepest(callee, frames, edges, path + [name], library, lib_frames, lib_edges)
        if depth > best:
            best, best_path = depth, sub
    return frames[name] + best, [name] + best_path


def main(argv):
    elf, size_tool, objdump = argv[1], argv[2], argv[3]
    flash_max, ram_max, stack_max = int(argv[4]), int(argv[5]), int(argv[6])
    sizes = sections(size_tool, elf)
    flash = sum(sizes.get(s, 0) for s in (".isr_vector", ".text", ".ARM.exidx", ".data"))
    ram = sizes.get(".data", 0) + sizes.get(".bss", 0) + sizes.get(".noinit", 0)
    frames, edges, problems = call_graph(argv[7:])
    lib_frames, lib_edges = library_graph(objdump, elf)
    library = set()
    try:
        main_depth, main_path = deepest("Reset_Handler", frames, edges, [], library, lib_frames, lib_edges)
        if "SysTick_Handler" not in frames:
            raise ValueError("SysTick_Handler: not in the image")
        isr_depth, isr_path = max(deepest(h, frames, edges, [], library, lib_frames, lib_edges)
                                  for h in HANDLERS if h in frames)
        fault_depth, fault_path = max(deepest(h, frames, edges, [], library, lib_frames, lib_edges)
                                      for h in FAULT_HANDLERS)
    except ValueError as e:
        problems.append(str(e))
        main_depth, main_path, isr_depth, isr_path, fault_depth, fault_path = 0, [], 0, [], 0, []
    stack = main_depth + EXCEPTION_FRAME_BYTES + isr_depth + EXCEPTION_FRAME_BYTES + fault_depth
    print(f"firmware: {elf}: flash {flash} B (budget {flash_max}), RAM {ram} B data+bss (budget {ram_max}), "
          f"worst-case stack {stack} B (budget {stack_max})")
    print(f"firmware: deepest path {main_depth} B: {' -> '.join(main_path)}")
    print(f"firmware: + exception frame {EXCEPTION_FRAME_BYTES} B + {' -> '.join(isr_path)} {isr_depth} B"
          f" + exception frame {EXCEPTION_FRAME_BYTES} B + {' -> '.join(fault_path)} {fault_depth} B")
    if library:
        print("firmware: library frames from the disassembly: " +
              ", ".join(f"{n} {lib_frames[n]} B" for n in sorted(library)))
    failed = False
    for what, value, limit in (("flash", flash, flash_max), ("RAM", ram, ram_max), ("stack", stack, stack_max)):
        if value > limit:
            print(f"firmware: {what} {value} B is over its budget of {limit} B", file=sys.stderr)
            failed = True
    for p in problems:
        print(f"firmware: stack bound not provable: {p}", file=sys.stderr)
        failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
