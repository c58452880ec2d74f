# A segmenter that keeps nothing of the thesis's gestures: their energy
# (about 100 units) never reaches this threshold.
segmenter: 1
model: kinetic-energy
threshold: 100000
