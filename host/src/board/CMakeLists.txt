# SPDX-License-Identifier: MIT
# petmoco::board sources (added to petmoco_host).
