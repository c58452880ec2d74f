segmenter: 1
model: kinetic-energy
weights: {shoulder: 1, elbow: heavy}
