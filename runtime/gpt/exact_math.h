// exp, sin and cos in double precision from + - * / alone, so the same inputs give the same
// bits on every CPU and C library (libm's may differ by an ulp between glibc builds and
// architectures): the GPT's sinusoidal position table and the sampler's softmax weights use
// them, and the tokens a seed draws must not depend on where they are drawn. Accurate to a few
// ulp of double (then usually rounded to float). Build with -ffp-contract=off.
#pragma once

namespace t2mx::gpt {

// e^x for |x| <= 700 (larger magnitudes clamp: 0 below, a huge finite value above).
double exact_exp(double x);
// sin x and cos x for |x| <= 1e6 (reduction by pi/2 in three parts).
void exact_sin_cos(double x, double* sin_x, double* cos_x);

}  // namespace t2mx::gpt
