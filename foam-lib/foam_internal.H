/*
 * foam_internal.H -- what the shim's translation units share (not part of the C
 * interface): the error guard around every shim call and the mesh of the open case.
 */
#ifndef CFDEM_VOF_FOAM_INTERNAL_H
#define CFDEM_VOF_FOAM_INTERNAL_H

#include "fvCFD.H"

#include <iostream>
#include <string>

#include "foam_shim.h"

// Message of the last error, returned by foam_last_error (defined in foam_shim.C).
extern std::string foamShimLastError;

// The mesh of the open case (defined in foam_shim.C).
const Foam::fvMesh& foamCaseMesh(const FoamCase* c);

namespace
{
inline void setError(const std::string& msg)
{
    foamShimLastError = msg;
}

inline std::string describe(const Foam::error& e)
{
    std::string msg = e.message();
    // Strip OpenFOAM's decoration (leading/trailing blank lines)
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
    while (!msg.empty() && (msg.front() == '\n' || msg.front() == ' ')) msg.erase(0, 1);
    return msg;
}

inline std::string describe(const Foam::IOerror& e)
{
    std::string msg = describe(static_cast<const Foam::error&>(e));
    std::string file = e.ioFileName();
    if (!file.empty() && file != "unknown")
    {
        msg += "\n    file: " + file;
        if (e.ioStartLineNumber() >= 0)
        {
            msg += " at line " + std::to_string(e.ioStartLineNumber());
        }
    }
    return msg;
}

// Run f, turning OpenFOAM's errors (thrown as exceptions) into a return code 1 and the
// message of foam_last_error.
template<class F>
int guarded(F&& f)
{
    try
    {
        f();
        std::cout.flush();
        return 0;
    }
    catch (const Foam::IOerror& e)
    {
        setError(describe(e));
    }
    catch (const Foam::error& e)
    {
        setError(describe(e));
    }
    catch (const std::exception& e)
    {
        setError(e.what());
    }
    catch (...)
    {
        setError("unknown C++ exception in the OpenFOAM shim");
    }
    std::cout.flush();
    return 1;
}
} // namespace

#endif
