/*
 * UEqn.C -- interFoam's UEqn.H: the momentum matrix with the locally averaged terms of
 * the CFD-DEM model (eps_f*rho in the time derivative and in the stress, the particle
 * momentum exchange Ksl (Us - U) + fExplicit), relaxed and constrained, and the momentum
 * predictor. interFoam's MRF terms are not here (no MRF).
 */

#include "foam_internal.H"

using namespace Foam;

// The face forces of interFoam's UEqn and pEqn besides the pressure: the surface tension
// and -ghf snGrad(rho). Single-phase: -ghf snGrad(rho) alone (zero, rho is uniform).
tmp<surfaceScalarField> interfaceAndBuoyancy(const FoamCase& c)
{
    if (c.mixture)
    {
        return c.mixture->surfaceTensionForce() - (*c.ghf)*fvc::snGrad(*c.rho);
    }
    return -(*c.ghf)*fvc::snGrad(*c.rho);
}

// UEqn.H. The matrix is returned to the pressure corrector (pEqn.C), which needs its A()
// and H(), as interFoam's pEqn.H uses the UEqn of UEqn.H.
tmp<fvVectorMatrix> solveUEqn(FoamCase* c)
{
    fvMesh& mesh = *c->mesh;
    pimpleControl& pimple = *c->pimple;
    volVectorField& U = *c->U;
    volScalarField& p_rgh = *c->p_rgh;
    const volScalarField& rhoEps = *c->rhoEps;
    const volScalarField& eps = *c->voidfraction;
    const surfaceScalarField& rhoPhi = *c->rhoPhi;
    fv::options& fvOptions = *c->fvOptions;

    // --- UEqn.H (porosity: eps_f*rho in the time derivative and in the stress; rhoPhi
    //     carries eps_f through the superficial flux; eps_f multiplies the forces)
    tmp<fvVectorMatrix> tUEqn
    (
        fvm::ddt(rhoEps, U) + fvm::div(rhoPhi, U)
      + c->turbulence->divDevRhoReff(rhoEps, U)
     ==
        fvOptions(rhoEps, U)
    );
    fvVectorMatrix& UEqn = tUEqn.ref();
    if (c->Ksl && c->couplingActive)
    {
        // Momentum exchange with the particles: -R_pf = Ksl (Us - U) + fExplicit
        UEqn += fvm::Sp(*c->Ksl, U);
        UEqn -= (*c->Ksl)*(*c->Us) + *c->fExplicit;
    }
    UEqn.relax();
    fvOptions.constrain(UEqn);

    if (pimple.momentumPredictor())
    {
        solve
        (
            UEqn
         ==
            eps*fvc::reconstruct
            (
                (
                    interfaceAndBuoyancy(*c)
                  - fvc::snGrad(p_rgh)
                ) * mesh.magSf()
            )
        );
        fvOptions.correct(U);
    }

    return tUEqn;
}
