/*
 * mcdem_model_id.h — the one place that names the mcdem normal model inside LIGGGHTS.
 *
 * LIGGGHTS identifies a normal model by a 6-bit integer that is packed into the granular
 * style hash (GranStyle::HASHCODE). Debian's LIGGGHTS 3.8 uses 0-4, 8, 9 (NORMAL_OFF) and
 * 10-12; 42 is free. Change it here only.
 */
#ifndef MCDEM_MODEL_ID_H
#define MCDEM_MODEL_ID_H

/** Normal-model identifier of `model mcdem`. */
#define MCDEM_NORMAL_MODEL_ID 42

/** The name used after `model` on pair_style gran / fix wall/gran, and as `pair_style mcdem`. */
#define MCDEM_NORMAL_MODEL_NAME "mcdem"

/** Name (fix ID and property name) of the per-particle stress-trace fix property/atom. */
#define MCDEM_STRESS_FIX_NAME "mcdemStressTrace"

/** Name of the fix property/atom of the law variants' extra per-particle sums (mc_volume lens|local,
 *  pressure lateral): 14 columns, see normal_model_mcdem.h. */
#define MCDEM_EXTRA_FIX_NAME "mcdemStressExtra"

/** Name of the optional fix property/atom (scalar) that receives each particle's multi-contact
 *  gain g_i when a deck defines it. */
#define MCDEM_GAIN_FIX_NAME "mcdemGain"

#endif /* MCDEM_MODEL_ID_H */
