# The five objects of the robustness study (dissertation 6.4.4).
names: [sphere, box, cylinder, torus, cone]
