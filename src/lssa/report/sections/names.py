"""Readable names of lssa.materials models, for the page."""

MODEL_NAMES = {
    "mooney_rivlin_5": "Mooney-Rivlin (5 parameters)",
    "mooney_rivlin_2": "Mooney-Rivlin (2 parameters)",
    "mooney_rivlin_3": "Mooney-Rivlin (3 parameters)",
    "mooney_rivlin_9": "Mooney-Rivlin (9 parameters)",
    "neo_hookean": "neo-Hookean",
    "yeoh": "Yeoh",
    "yeoh_1": "Yeoh (1 term)",
    "yeoh_2": "Yeoh (2 terms)",
    "yeoh_3": "Yeoh (3 terms)",
    "ogden_1": "Ogden (1 term)",
    "ogden_2": "Ogden (2 terms)",
    "ogden_3": "Ogden (3 terms)",
    "gent": "Gent",
    "arruda_boyce": "Arruda-Boyce",
}
