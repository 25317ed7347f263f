"""recognize: photo -> what the animal is (species, breeds, ImageNet top-5, confidence) and where (mask, crop).

Domain code: :func:`animallift.recognize.recognition.recognize` — the frozen ImageNet classifier (trained on real
photos) on the animal crop and the whole frame, its classes summed per species and per breed-table entry, and
the animal mask of :mod:`animallift.photo.mask`. Every model stage crops to this stage's ``crop_box``.
"""
from __future__ import annotations

from animallift.engine.stage import ImageInput, declare
from animallift.recognize.recognition import RecognizeConfig, Recognition
from animallift.stages._model import package_weight_files


def recognize(p: RecognizeConfig, *, image: ImageInput) -> Recognition:
    from animallift.imaging import load_image
    from animallift.recognize.recognition import recognize as read_photo

    return read_photo(load_image(image.path), p)


DECLARATION = declare(stage="recognize", implementation="imagenet_recognize", version="3", fn=recognize,
                      files=package_weight_files)
