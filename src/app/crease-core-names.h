/* SPDX-License-Identifier: GPL-3.0-or-later */
/* English names the core returns and the editor shows through _(): listed here for
 * xgettext only (po/POTFILES.in), so that they are in the translation template. */
#pragma once

#if 0
/* crease_role_name () */
N_("source neutral") N_("source expression") N_("target neutral") N_("result")
/* crease_part_name () */
N_("profile") N_("right brow") N_("left brow") N_("nose") N_("right eye") N_("left eye")
N_("mouth") N_("inner lip")
#endif
