/*
 * preinit.c -- linked into the cfdemSolverVOF executable only (build.rs), which links the
 * shim and OpenFOAM's libraries as interFoam does (at start-up, not by dlopen).
 *
 * OpenFOAM's libraries read $WM_PROJECT_DIR/etc in their static initialisers, which the
 * dynamic loader runs before main. The solver needs no OpenFOAM environment: if
 * WM_PROJECT_DIR is unset, this pre-initialiser (DT_PREINIT_ARRAY, run before the
 * initialisers of every shared library) executes the solver again with
 * WM_PROJECT_DIR=/usr/share/openfoam (Debian's location) added to its environment. A
 * setenv here would not last: libc's start-up sets environ from the original envp after
 * the pre-initialisers.
 */

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char foamDirVar[] = "WM_PROJECT_DIR=";

static void cfdemFoamEnvironment(int argc, char** argv, char** envp)
{
    (void)argc;
    size_t n = 0;
    for (; envp && envp[n]; ++n)
    {
        if (strncmp(envp[n], foamDirVar, sizeof foamDirVar - 1) == 0)
        {
            return;
        }
    }
    char** env = malloc((n + 2)*sizeof *env);
    if (!env)
    {
        return;
    }
    if (n)
    {
        memcpy(env, envp, n*sizeof *env);
    }
    env[n] = (char*)"WM_PROJECT_DIR=/usr/share/openfoam";
    env[n + 1] = NULL;
    execve("/proc/self/exe", argv, env);
    /* The exec failed: carry on, OpenFOAM then reports the etc files it cannot find. */
    free(env);
}

__attribute__((section(".preinit_array"), used))
static void (*const cfdemPreinit)(int, char**, char**) = cfdemFoamEnvironment;
