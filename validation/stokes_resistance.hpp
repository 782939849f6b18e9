// Exact creeping-flow resistances for a sphere near contact, the references the near-contact
// model is held against (issue 21): Brenner's (1961) bipolar-coordinate series for a sphere of
// radius a whose centre is at distance h from a plane, moving along the normal at speed U,
// F = 6 pi mu a U lambda(h/a).
//  - rigid plane (a no-slip wall):           lambda_wall
//  - free plane (zero shear stress):          lambda_free; by symmetry this is also each of two
//    equal spheres approaching one another along their line of centres at U each, with the
//    plane midway: centre distance 2h, gap 2(h - a).
// Both tend to 1 far away; near contact they follow the lubrication asymptotes the law of
// eqs 2.16a/b is built on (Cox & Brenner 1967: 1/eps - ln(eps)/5 + 0.9713 for the wall).
#pragma once

namespace settler::validation {

double brenner_lambda_wall(double h_over_a);  // h/a > 1
double brenner_lambda_free(double h_over_a);  // h/a > 1

}  // namespace settler::validation
