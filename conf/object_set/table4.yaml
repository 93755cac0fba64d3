# The dissertation's Table 4 objects (19 distinct; Bucket is listed twice), by library name.
names: [banana, beer_bottle, square_bowl, bucket, clothes_iron, headphones, hair_brush, hammer,
  kitchen_knife, mug, dust_pan, frying_pan, screwdriver, telephone_handset, light_bulb, cup,
  power_drill, onion, spoon]
