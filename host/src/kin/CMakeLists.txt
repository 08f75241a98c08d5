# SPDX-License-Identifier: MIT
# petmoco::kin sources (added to petmoco_host).
