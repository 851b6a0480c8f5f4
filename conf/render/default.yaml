# How recorded episodes are rendered into a dataset (pipeline/dataset): composed into both
# render_dataset (at its top level: render_dataset.image_height, ...) and generate_demos.render.
cameras: [ego]
image_height: 128
image_width: 128
use_videos: true
