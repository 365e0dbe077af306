/*
 * dictionary.C -- the dictionary API: entries of the case's dictionaries (fvSolution,
 * controlDict, fvSchemes) and of any dictionary file read by path (foam_dict_*), with
 * OpenFOAM's own parser ($macro, #include, #eval, regex keys).
 */

#include "foam_internal.H"

#include "IFstream.H"

#include <map>
#include <memory>

using namespace Foam;

namespace
{
// Dictionary files read by foam_dict_read, by path, for the life of the process.
std::map<std::string, std::unique_ptr<dictionary>> dictFiles;

const dictionary& dictFile(const char* path)
{
    auto it = dictFiles.find(path);
    if (it == dictFiles.end())
    {
        FatalErrorInFunction << path << " has not been read" << exit(FatalError);
    }
    return *it->second;
}

// The dictionary at a '/'-separated path inside d (nullptr if absent or not a dictionary).
const dictionary* subDictAt(const dictionary& d, const std::string& path)
{
    const dictionary* cur = &d;
    std::string rest = path;
    while (!rest.empty())
    {
        const std::string::size_type slash = rest.find('/');
        const std::string key = rest.substr(0, slash);
        rest = slash == std::string::npos ? "" : rest.substr(slash + 1);
        if (key.empty()) continue;
        // As OpenFOAM's subDict: the literal key (a pattern key too, by its text), else a
        // pattern key that matches (CFDEM's `"(twoWayMPIProps|M2MProps)" { ... }`).
        const entry* e = cur->findEntry(word(key, false), keyType::REGEX);
        if (!e || !e->isDict()) return nullptr;
        cur = &e->dict();
    }
    return cur;
}
} // namespace

extern "C" {

int foam_solver_dict_entry(const FoamCase* c, const char* field, const char* key,
                           char* buf, int buf_len)
{
    int found = 1;
    int rc = guarded([&]()
    {
        const dictionary& d = c->mesh->solverDict(word(field));
        const entry* e = d.findEntry(word(key), keyType::REGEX);
        if (e)
        {
            found = 0;
            copyOut(tokensToString(e->stream()), buf, buf_len);
        }
    });
    return rc ? -1 : found;
}

int foam_control_dict_entry(const FoamCase* c, const char* key, char* buf, int buf_len)
{
    int found = 1;
    int rc = guarded([&]()
    {
        const entry* e = c->runTime->controlDict().findEntry(word(key), keyType::LITERAL);
        if (e)
        {
            found = 0;
            copyOut(tokensToString(e->stream()), buf, buf_len);
        }
    });
    return rc ? -1 : found;
}

int foam_scheme(const FoamCase* c, const char* kind, const char* name, char* buf, int buf_len)
{
    return guarded([&]()
    {
        const fvMesh& mesh = *c->mesh;
        const std::string k(kind);
        const word n(name);
        std::string s;
        if (k == "div") s = tokensToString(mesh.divScheme(n));
        else if (k == "ddt") s = tokensToString(mesh.ddtScheme(n));
        else if (k == "grad") s = tokensToString(mesh.gradScheme(n));
        else if (k == "interpolation") s = tokensToString(mesh.interpolationScheme(n));
        else if (k == "laplacian") s = tokensToString(mesh.laplacianScheme(n));
        else if (k == "snGrad") s = tokensToString(mesh.snGradScheme(n));
        else
        {
            FatalErrorInFunction << "unknown scheme kind " << k << exit(FatalError);
        }
        copyOut(s, buf, buf_len);
    });
}

int foam_dict_read(const char* path)
{
    FatalError.throwExceptions();
    FatalIOError.throwExceptions();
    int missing = 0;
    int rc = guarded([&]()
    {
        if (dictFiles.count(path)) return;
        const fileName name(path);
        if (!isFile(name))
        {
            missing = 1;
            return;
        }
        IFstream is(name);
        if (!is.good())
        {
            FatalIOErrorInFunction(is) << "cannot open " << name << exit(FatalIOError);
        }
        dictFiles[path].reset(new dictionary(is, true));
    });
    return rc ? -1 : missing;
}

int foam_dict_entry(const char* path, const char* key_path, char* buf, int buf_len, int* line)
{
    int found = 1;
    *line = -1;
    int rc = guarded([&]()
    {
        const dictionary& d = dictFile(path);
        const std::string keyPath(key_path);
        const std::string::size_type slash = keyPath.rfind('/');
        const dictionary* parent =
            slash == std::string::npos ? &d : subDictAt(d, keyPath.substr(0, slash));
        const std::string key = slash == std::string::npos ? keyPath : keyPath.substr(slash + 1);
        if (!parent) return;
        const entry* e = parent->findEntry(word(key, false), keyType::REGEX);
        if (!e) return;
        found = 0;
        *line = e->startLineNumber();
        copyOut(e->isDict() ? std::string("{dictionary}") : tokensToString(e->stream()), buf, buf_len);
    });
    return rc ? -1 : found;
}

int foam_dict_keys(const char* path, const char* dict_path, char* buf, int buf_len)
{
    return guarded([&]()
    {
        const dictionary* sub = subDictAt(dictFile(path), dict_path);
        std::string keys;
        if (sub)
        {
            for (const entry& e : *sub)
            {
                if (!keys.empty()) keys += ' ';
                keys += e.keyword();
                if (e.isDict()) keys += '/';
            }
        }
        copyOut(keys, buf, buf_len);
    });
}

} // extern "C"
