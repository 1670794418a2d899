/*
 * uml-launch PROGRAM [ARG...]: exec PROGRAM (linux.uml) with the host's
 * extended FPU state hidden from ptrace.
 *
 * Why: the UML 6.1 kernel in Debian 12 saves and restores its processes'
 * FPU registers with PTRACE_{GET,SET}REGSET(NT_X86_XSTATE) into a fixed
 * buffer.  Hosts with AMX have a much larger XSAVE area, and a current host
 * kernel rejects a short SETREGSET with EFAULT, so the guest's init dies
 * ("ptrace set fp regs failed, errno = 14") before it runs a single line.
 * UML probes XSTATE support once at boot and falls back to the classic
 * 512-byte FXSAVE path (PTRACE_{GET,SET}FPREGS) when the probe fails.  A
 * seccomp filter that answers exactly those two ptrace requests with EIO
 * makes the probe fail; nothing else is touched.  The x87/SSE state the
 * fallback carries is all that user code in the guest is given anyway.
 */
#define _GNU_SOURCE
#include <elf.h>
#include <errno.h>
#include <stddef.h>
#include <stdio.h>
#include <sys/prctl.h>
#include <sys/ptrace.h>
#include <sys/syscall.h>
#include <unistd.h>
#include <linux/audit.h>
#include <linux/filter.h>
#include <linux/seccomp.h>

#if defined(__x86_64__)
static int hide_xstate_from_ptrace(void)
{
    struct sock_filter filter[] = {
        BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, arch)),
        BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, AUDIT_ARCH_X86_64, 0, 7),
        BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, nr)),
        BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, __NR_ptrace, 0, 5),
        BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, args[0])),
        BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, PTRACE_GETREGSET, 1, 0),
        BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, PTRACE_SETREGSET, 0, 2),
        BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, args[2])),
        BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, NT_X86_XSTATE, 1, 0),
        BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
        BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ERRNO | EIO),
    };
    struct sock_fprog prog = {
        .len = (unsigned short)(sizeof filter / sizeof filter[0]),
        .filter = filter,
    };
    if (prctl(PR_SET_NO_NEW_PRIVS, 1L, 0L, 0L, 0L) != 0 ||
        prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, &prog) != 0) {
        perror("uml-launch: seccomp");
        return -1;
    }
    return 0;
}
#endif

int main(int argc, char **argv)
{
    if (argc < 2) {
        fputs("usage: uml-launch PROGRAM [ARG...]\n", stderr);
        return 2;
    }
#if defined(__x86_64__)
    if (hide_xstate_from_ptrace() != 0) {
        return 125;
    }
#endif
    execvp(argv[1], argv + 1);
    perror("uml-launch: exec");
    return 125;
}
