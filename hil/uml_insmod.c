/*
 * uml-insmod MODULE.ko[:PARAMS]...: load kernel modules with finit_module(2),
 * each with its parameters after a colon ("vcan.ko:echo=1").
 *
 * Why not kmod's insmod: inside the UML guest (hostfs root, Debian 12's
 * kmod 30) insmod gives up with EINVAL before it even calls into the
 * kernel, while the same file loads fine through the system call.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/syscall.h>
#include <unistd.h>

int main(int argc, char **argv)
{
    int status = 0;
    for (int i = 1; i < argc; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s", argv[i]);
        char *colon = strrchr(path, ':');
        const char *params = "";
        if (colon != NULL && strstr(colon, ".ko") == NULL) {
            *colon = '\0';
            params = colon + 1;
        }
        int fd = open(path, O_RDONLY | O_CLOEXEC);
        if (fd < 0 || syscall(SYS_finit_module, fd, params, 0) != 0) {
            if (errno != EEXIST) {
                fprintf(stderr, "uml-insmod: %s: %s\n", argv[i], strerror(errno));
                status = 1;
            }
        }
        if (fd >= 0) {
            close(fd);
        }
    }
    return status;
}
