/*
 * foam_parallel.C -- the parallel part of the shim: OpenFOAM's Pstream for decomposed
 * cases run with -parallel (argList initialises MPI through Debian's libPstream for Open
 * MPI). The values across processor patches, the face synchronisation of the MULES limiter
 * and the global reductions are OpenFOAM's own (processorFvPatchField evaluation,
 * syncTools, reduce): no transport of the solver's.
 */

#include "foam_internal.H"

#include "processorFvPatch.H"
#include "syncTools.H"
#include "calculatedFvPatchFields.H"

using namespace Foam;

namespace
{
// Work fields for the processor-patch exchange of cell values (made on first use).
volScalarField* haloScalar = nullptr;
volVectorField* haloVector = nullptr;

template<class Type>
GeometricField<Type, fvPatchField, volMesh>* makeHalo(const fvMesh& mesh)
{
    // Calculated patches: the constraint patches (processor, cyclic, empty) get their own
    // conditions, so the processor patches exchange with their neighbours on evaluation.
    return new GeometricField<Type, fvPatchField, volMesh>
    (
        IOobject
        (
            "cfdemSolverVOF:halo", mesh.time().timeName(), mesh,
            IOobject::NO_READ, IOobject::NO_WRITE, false
        ),
        mesh,
        dimensioned<Type>(dimless, Zero),
        calculatedFvPatchField<Type>::typeName
    );
}

// Copy the cells in, evaluate the coupled patches, copy the processor patches' neighbour
// values out (face-indexed, nCmpt values per face).
template<class Type>
void exchange
(
    GeometricField<Type, fvPatchField, volMesh>& f,
    const double* cells,
    double* out
)
{
    const label nCmpt = pTraits<Type>::nComponents;
    const fvMesh& mesh = f.mesh();
    Field<Type>& internal = f.primitiveFieldRef();
    std::copy(cells, cells + nCmpt*internal.size(), reinterpret_cast<double*>(internal.data()));
    f.correctBoundaryConditions();
    forAll(mesh.boundary(), patchi)
    {
        const fvPatch& fp = mesh.boundary()[patchi];
        if (!isA<processorFvPatch>(fp) || !fp.size()) continue;
        const Field<Type> nb(f.boundaryField()[patchi].patchNeighbourField());
        const double* src = reinterpret_cast<const double*>(nb.cdata());
        std::copy(src, src + nCmpt*nb.size(), out + nCmpt*fp.start());
    }
}
} // namespace


extern "C" {

int foam_par_run(void)
{
    return Pstream::parRun() ? 1 : 0;
}

int foam_my_proc_no(void)
{
    return Pstream::myProcNo();
}

int foam_n_procs(void)
{
    return Pstream::nProcs();
}

int foam_reduce(double* values, int n, int op)
{
    return guarded([&]()
    {
        if (op < 0 || op > 2)
        {
            FatalErrorInFunction << "unknown reduction " << op << exit(FatalError);
        }
        for (int i = 0; i < n; ++i)
        {
            scalar v = values[i];
            if (op == 0) reduce(v, sumOp<scalar>());
            else if (op == 1) reduce(v, minOp<scalar>());
            else reduce(v, maxOp<scalar>());
            values[i] = v;
        }
    });
}

int foam_allgather(const double* local, int n, double* out, int total)
{
    return guarded([&]()
    {
        List<scalarList> all(Pstream::nProcs());
        all[Pstream::myProcNo()] = UList<scalar>(const_cast<double*>(local), n);
        Pstream::gatherList(all);
        Pstream::scatterList(all);
        label k = 0;
        for (const scalarList& l : all)
        {
            if (k + l.size() > total)
            {
                FatalErrorInFunction << "more than " << total << " values" << exit(FatalError);
            }
            std::copy(l.begin(), l.end(), out + k);
            k += l.size();
        }
        if (k != total)
        {
            FatalErrorInFunction << k << " values, not " << total << exit(FatalError);
        }
    });
}

int foam_sum_list(double* values, int n)
{
    return guarded([&]()
    {
        List<scalar> v(UList<scalar>(values, n));
        Pstream::listCombineGather(v, plusEqOp<scalar>());
        Pstream::listCombineScatter(v);
        std::copy(v.begin(), v.end(), values);
    });
}

int foam_voidfraction_sync(FoamCase* c)
{
    return guarded([&]()
    {
        if (!Pstream::parRun()) return;
        if (Pstream::defaultCommsType != Pstream::commsTypes::nonBlocking)
        {
            FatalErrorInFunction << "OptimisationSwitches commsType must be nonBlocking"
                << exit(FatalError);
        }
        volScalarField::Boundary& bf = c->voidfraction->boundaryFieldRef();
        const label nReq = UPstream::nRequests();
        forAll(bf, patchi)
        {
            if (isA<processorFvPatch>(bf[patchi].patch()))
            {
                bf[patchi].initEvaluate(Pstream::commsTypes::nonBlocking);
            }
        }
        UPstream::waitRequests(nReq);
        forAll(bf, patchi)
        {
            if (isA<processorFvPatch>(bf[patchi].patch()))
            {
                bf[patchi].evaluate(Pstream::commsTypes::nonBlocking);
            }
        }
    });
}

int foam_processor_neighbour(FoamCase* c, const double* cells, int ncmpt, double* out)
{
    return guarded([&]()
    {
        const fvMesh& mesh = foamCaseMesh(c);
        if (ncmpt == 1)
        {
            if (!haloScalar) haloScalar = makeHalo<scalar>(mesh);
            exchange(*haloScalar, cells, out);
        }
        else if (ncmpt == 3)
        {
            if (!haloVector) haloVector = makeHalo<vector>(mesh);
            exchange(*haloVector, cells, out);
        }
        else
        {
            FatalErrorInFunction << "cell fields of 1 or 3 components, not " << ncmpt
                << exit(FatalError);
        }
    });
}

int foam_sync_face_min(FoamCase* c, double* faces)
{
    return guarded([&]()
    {
        const fvMesh& mesh = foamCaseMesh(c);
        UList<scalar> all(faces, mesh.nFaces());
        syncTools::syncFaceList(mesh, all, minEqOp<scalar>());
    });
}

} // extern "C"

extern "C" {

void foam_exit(int code)
{
    Info<< flush;
    std::cout.flush();
    // MPI_Finalize (code 0) or MPI_Abort (the other ranks are ended too), then exit
    UPstream::exit(code);
}

} // extern "C"
